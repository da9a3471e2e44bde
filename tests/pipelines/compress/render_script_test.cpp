// scripts/render.py (python3-vtk9, off screen under xvfb-run) renders a frame of each series
// write_vtk_series writes. Skipped where VTK's Python module or xvfb-run is missing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

#include "pipelines/compress/vtk_output.hpp"
#include "tests/pipelines/compress/synthetic_run.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

TEST(RenderScript, RendersAFrameOfEachSeriesSlow) {
  const std::string py = testing::python_with_vtk();
  if (py.empty()) GTEST_SKIP() << "python3 with vtk (python3-vtk9) missing";
  const bool display = std::getenv("DISPLAY") && *std::getenv("DISPLAY");
  if (!display && std::system("command -v xvfb-run > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no display and no xvfb-run (package xvfb)";
  const CompressionRun run = testing::synthetic_run();
  const fs::path out = fs::temp_directory_path() / "pipes_render_test";
  fs::remove_all(out);
  fs::create_directories(out);
  write_vtk_series(run, {0, 1}, {"initial", "final"}, 1.0 / 3.0, true, out);
  const std::string cmd = std::string(display ? "" : "xvfb-run -a ") + py + " " +
                          (fs::path(GANGUE_SOURCE_DIR) / "scripts" / "render.py").string() + " " +
                          out.string() + " --frame -1 --size 320x240 --out " +
                          (out / "png").string() + " > " + (out / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(out / "log.txt").rdbuf();
  std::ostringstream log;
  log << std::ifstream(out / "log.txt").rdbuf();
  // The last frame (index 1, "final") of each series; the synthetic run has 3 spheres and 2
  // contacts, and the walls 50 cells.
  EXPECT_NE(log.str().find("particles_001.png\tfinal\t3 points"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("contacts_001.png\tfinal\t4 points\t2 cells"), std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("walls_001.png\tfinal"), std::string::npos) << log.str();
  for (const char* f : {"particles_001.png", "contacts_001.png", "walls_001.png"}) {
    const cv::Mat img = cv::imread((out / "png" / f).string());
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_EQ(img.cols, 320) << f;
    EXPECT_EQ(img.rows, 240) << f;
    cv::Mat grey;
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    EXPECT_GT(cv::countNonZero(grey < 250), 200) << f << ": something is drawn on the white";
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace pipelines

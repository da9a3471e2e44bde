#include "pipelines/compress/plots.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "tests/pipelines/compress/synthetic_run.hpp"

namespace pipelines {
namespace {

bool is_svg(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::string head(400, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return head.find("<svg") != std::string::npos;
}

// Each plot is a decodable, non-blank PNG of the expected size with a vector SVG beside it;
// the measured curve, when given, adds its points (orange squares) to the curve plot.
TEST(Plots, WritesPngsWithSvgsBeside) {
  const CompressionRun run = testing::synthetic_run();
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "pipes_plots_test";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  MacroAnalysis macro = analyse_macro(run.curve, {1e6}, 2);
  const auto files =
      write_compression_plots(run, macro, {0, 1}, {"initial", "final"}, 1.0 / 3.0, 0.02, out);
  ASSERT_EQ(files.size(), 4u);  // curve, two sections, trajectories
  for (const std::string& f : files) {
    const cv::Mat img = cv::imread((out / f).string());
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_GE(img.cols, 700) << f;
    EXPECT_GE(img.rows, 500) << f;
    // Not blank: some pixels are drawn.
    EXPECT_LT(cv::mean(img)[0], 254.5) << f;
    EXPECT_TRUE(is_svg(out / std::filesystem::path(f).replace_extension(".svg"))) << f;
  }
  const cv::Mat plain = cv::imread((out / "stress_strain.png").string());
  ExperimentComparison measured;
  measured.stress = {0.2e6, 0.5e6};
  measured.strain_measured = {0.5 * run.curve.back().strain, 0.8 * run.curve.back().strain};
  measured.max_error = 0.1;
  macro.experiment = measured;
  write_compression_plots(run, macro, {0, 1}, {"initial", "final"}, 1.0 / 3.0, 0.02, out);
  const cv::Mat with = cv::imread((out / "stress_strain.png").string());
  ASSERT_EQ(with.size(), plain.size());
  // Orange (235, 140, 20) pixels appear only with the measured points.
  auto orange = [](const cv::Mat& m) {
    cv::Mat mask;
    cv::inRange(m, cv::Scalar(0, 110, 200), cv::Scalar(60, 170, 255), mask);  // BGR
    return cv::countNonZero(mask);
  };
  EXPECT_EQ(orange(plain), 0);
  EXPECT_GT(orange(with), 50);
  write_line_plot(out / "line.png", "t", "x [mm]", "y [MPa]",
                  {{"a", {0, 1, 2}, {1, 3, 2}, {255, 0, 0}, true}});
  EXPECT_FALSE(cv::imread((out / "line.png").string()).empty());
  EXPECT_TRUE(is_svg(out / "line.svg"));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace pipelines

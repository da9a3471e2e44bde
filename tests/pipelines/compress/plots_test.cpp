#include "pipelines/compress/plots.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "tests/pipelines/compress/synthetic_run.hpp"

namespace pipelines {
namespace {

TEST(Plots, WritesDecodablePngs) {
  const CompressionRun run = testing::synthetic_run();
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "pipes_plots_test";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const MacroAnalysis macro = analyse_macro(run.curve, {1e6}, 2);
  const auto files =
      write_compression_plots(run, macro, {0, 1}, {"initial", "final"}, 1.0 / 3.0, 0.02, out);
  ASSERT_EQ(files.size(), 4u);  // curve, two sections, trajectories
  for (const std::string& f : files) {
    const cv::Mat img = cv::imread((out / f).string());
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_GT(img.cols, 400) << f;
    // Not blank: some pixels are drawn.
    EXPECT_LT(cv::mean(img)[0], 254.5) << f;
  }
  write_line_plot(out / "line.png", "t", "x", "y",
                  {{"a", {0, 1, 2}, {1, 3, 2}, {255, 0, 0}, true}});
  EXPECT_FALSE(cv::imread((out / "line.png").string()).empty());
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace pipelines

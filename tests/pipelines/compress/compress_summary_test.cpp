#include "pipelines/compress/compress_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/pipelines/compress/synthetic_run.hpp"

namespace pipelines {
namespace {

CompressSummary synthetic_summary() {
  const CompressionRun run = testing::synthetic_run();
  CompressSpec spec;
  spec.loading.target_stress = 1e6;
  const MacroAnalysis macro = analyse_macro(run.curve, {0.5e6}, 2);
  std::vector<MicroState> micro;
  for (const StateSnapshot& s : run.snapshots) {
    micro.push_back(analyse_state(s, run, 1.0 / 3.0, 4));
    micro.back().label = s.label;
  }
  const std::vector<MotionStats> motion = {analyse_motion(run.snapshots[0], run.snapshots[1])};
  return make_compress_summary(spec, run, macro, micro, motion, "synthetic.toml");
}

TEST(CompressSummary, WrittenReadAndWrittenAgainIsTheSameText) {
  CompressSummary s = synthetic_summary();
  s.plot_files = std::vector<std::string>{"stress_strain.png"};
  const std::string text = to_json(s).dump(2);
  const CompressSummary back = compress_summary_from_json(nlohmann::json::parse(text));
  EXPECT_EQ(to_json(back).dump(2), text);
  // The synthetic curve is sigma = 1 MPa (eps / 0.05)^2: 1 MPa at strain 0.05, 2 and 4 never.
  EXPECT_NEAR(back.strain_at_MPa(1), 0.05, 1e-12);
  EXPECT_TRUE(std::isnan(back.strain_at_MPa(2)));
  EXPECT_TRUE(to_json(s)["strain_at"]["4_MPa"].is_null()) << "NaN is written as null";
  ASSERT_EQ(back.states.size(), 2u);
  EXPECT_EQ(back.states[1].state, "final");
  EXPECT_EQ(back.states[1].force_chains, 1);
  EXPECT_DOUBLE_EQ(back.states[1].max_contact_force_N, 11.0);
  EXPECT_EQ(back.sample.particles, 2u);
  ASSERT_TRUE(back.plot_files.has_value());
  EXPECT_FALSE(back.vtk_files.has_value());
}

// The run's warnings end the terminal summary, one line each, as summary.json keeps them.
TEST(CompressSummary, TheTerminalSummaryRepeatsTheWarnings) {
  CompressSummary s = synthetic_summary();
  s.dem.warnings = {"the platen first carried load 14.6 mm above the bed's mean surface"};
  const std::string text = summary_text(s, "out");
  EXPECT_NE(text.find("  warning: the platen first carried load 14.6 mm"), std::string::npos)
      << text;
  s.dem.warnings.clear();
  EXPECT_EQ(summary_text(s, "out").find("warning:"), std::string::npos);
}

TEST(CompressSummary, AFileWithAMissingKeyIsRefusedNamingTheFile) {
  const auto f = std::filesystem::temp_directory_path() / "gangue_summary_missing.json";
  nlohmann::json j = to_json(synthetic_summary());
  j["loading"].erase("final_strain");
  std::ofstream(f) << j.dump();
  try {
    read_compress_summary(f);
    FAIL() << "a summary without loading.final_strain was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("final_strain"), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

TEST(CompressSummary, BesideTheStudyStrainsAndRelativeErrors) {
  const CompressionRun run = testing::synthetic_run();
  CompressSpec spec;
  spec.analysis.compare_study = true;
  const MacroAnalysis macro = analyse_macro(run.curve, {0.5e6}, 2);
  const CompressSummary s = make_compress_summary(spec, run, macro, {}, {}, "synthetic.toml");
  ASSERT_TRUE(s.study.has_value());
  const SummaryStudy& c = *s.study;
  ASSERT_EQ(c.points.size(), 4u);
  // Rows every 0.0025 strain with stress (k / 20)^2 MPa: 0.1 MPa lies between k = 6 (0.09) and
  // k = 7 (0.1225 MPa), linearly interpolated; 1.1 MPa and above are never reached.
  const double e01 = 0.015 + 0.0025 * (0.1 - 0.09) / (0.1225 - 0.09);
  EXPECT_NEAR(c.points[0].strain, e01, 1e-12);
  EXPECT_NEAR(c.points[0].E_R, (0.046 - e01) / 0.046, 1e-12);
  EXPECT_DOUBLE_EQ(c.points[3].strain_study, 0.173);
  EXPECT_TRUE(std::isnan(c.points[1].strain));
  EXPECT_NEAR(c.mean_E_R, (0.046 - e01) / 0.046, 1e-12) << "the mean is over the points reached";
  EXPECT_DOUBLE_EQ(c.contacts[1].study, 13571);
  EXPECT_DOUBLE_EQ(c.max_contact_force_N[0].study, 466);
  const nlohmann::json j = to_json(s);
  EXPECT_DOUBLE_EQ(j["comparison"]["study"]["points"][2]["stress_MPa"].get<double>(), 1.78);
  EXPECT_TRUE(j["comparison"]["study"]["points"][2]["E_R"].is_null());
  EXPECT_EQ(to_json(compress_summary_from_json(j)).dump(), j.dump());
}

}  // namespace
}  // namespace pipelines

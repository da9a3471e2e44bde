// Levelling of the top before loading (compression.level_stress): on the tiny CI run under a
// half-diameter indenter, a platen of the drum's diameter comes down from the highest grain,
// carries the levelling stress, is lifted off and given back the indenter's diameter; the
// bed is measured after settling again; summary.json keeps the bed as deposited; a run
// interrupted while the bed settles after levelling resumes bitwise. Bad values:
// compress_spec_test.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/common/config.hpp"
#include "pipelines/compress/checkpoint.hpp"
#include "pipelines/compress/compress_report.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/compress_summary.hpp"
#include "pipelines/compress/compression.hpp"
#include "tests/pipelines/compress/tiny_ci_run.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> levelled_overrides() {
  std::vector<std::string> o = tiny_ci::kOverrides;
  o.push_back("compression.platen_diameter=\"15 mm\"");  // an indenter, half the drum
  o.push_back("compression.level_stress=\"5 kPa\"");
  return o;
}

CompressSpec levelled_spec() {
  return read_compress_spec(Config::load(tiny_ci::kSample, levelled_overrides()));
}

TEST(Levelling, AFullPlatenCarriesTheStressAndTheIndenterLoadsTheSettledBed) {
  const CompressSpec spec = levelled_spec();
  std::vector<std::string> messages;
  const CompressionRun run =
      run_compression(spec, 11, [&](const std::string& m) { messages.push_back(m); });
  ASSERT_TRUE(run.target_reached) << run.stop_reason;
  const BedState& b = run.bed;
  EXPECT_EQ(b.level_stress, 5e3);
  EXPECT_GT(b.level_steps, 0);
  // It came down from the highest top as deposited and stopped on the bed, above its
  // deposited mean surface (it rests on the highest grains).
  EXPECT_LT(b.level_platen_z, b.level_top_max_before);
  EXPECT_GT(b.level_platen_z, b.level_height_before);
  // The bed is measured after levelling and settling: its rms speed is the settled one, its
  // mean surface and highest top no higher than as deposited (1 um of elastic rebound).
  EXPECT_LT(b.rms_speed, spec.deposition.settle_speed);
  EXPECT_GT(b.time, b.level_end_time);
  EXPECT_LE(b.height, b.level_height_before + 1e-6);
  EXPECT_LE(b.top_max, b.level_top_max_before + 1e-6);
  EXPECT_DOUBLE_EQ(run.initial_height, b.height);
  // The loading platen is the indenter again, seated on the levelled bed.
  EXPECT_DOUBLE_EQ(run.walls[run.platen_wall].radius, 0.0075);
  EXPECT_LT(run.seating_z, b.top_max);
  bool said_levelling = false;
  for (const std::string& m : messages)
    said_levelling |= m.find("levelling: carried 5 kPa") != std::string::npos;
  EXPECT_TRUE(said_levelling);

  // summary.json: the levelled bed, and the bed as deposited under bed.levelling.
  const fs::path out = tiny_ci::fresh_dir("gangue_level", "summary");
  write_compress_results(spec, run, "ci.toml", out);
  const CompressSummary s = read_compress_summary(out / "summary.json");
  EXPECT_DOUBLE_EQ(s.bed.levelling.stress_kPa, 5.0);
  EXPECT_DOUBLE_EQ(s.bed.levelling.height_before_mm, b.level_height_before * 1e3);
  EXPECT_DOUBLE_EQ(s.bed.levelling.top_max_before_mm, b.level_top_max_before * 1e3);
  EXPECT_DOUBLE_EQ(s.bed.levelling.platen_mm, b.level_platen_z * 1e3);
  EXPECT_EQ(s.bed.levelling.steps, b.level_steps);
  EXPECT_DOUBLE_EQ(s.bed.height_mm, b.height * 1e3);
  EXPECT_NE(summary_text(s, out).find("levelled at 5 kPa"), std::string::npos);
  fs::remove_all(out);
}

TEST(Levelling, ARunInterruptedWhileTheLevelledBedSettlesResumesBitwise) {
  const CompressSpec spec = levelled_spec();
  const CompressionRun straight = run_compression(spec, 11);
  const fs::path dir = tiny_ci::fresh_dir("gangue_level", "resume");
  const fs::path file = dir / "checkpoint.bin";
  // Stop at the first checkpoint opportunity after the platen was lifted off.
  bool lifted = false;
  RunControl c;
  c.checkpoint_file = file;
  c.identity.config_file = tiny_ci::kSample.string();
  c.identity.seed = 11;
  c.stop_requested = [&lifted] { return lifted; };
  EXPECT_THROW(
      run_compression(
          spec, 11,
          [&lifted](const std::string& m) { lifted |= m.find("lifted off") != std::string::npos; },
          &c),
      RunInterrupted);
  const CompressCheckpoint ck = read_checkpoint(file);
  EXPECT_EQ(ck.cursor.phase, RunCursor::Phase::kDeposition);
  EXPECT_TRUE(ck.cursor.levelled);
  EXPECT_EQ(ck.bed.level_steps, straight.bed.level_steps);
  EXPECT_LT(ck.dem.step, straight.bed.steps);

  RunControl never = c;
  never.stop_requested = [] { return false; };
  const CompressionRun resumed = resume_compression(spec, ck, {}, &never);
  EXPECT_EQ(resumed.bed.steps, straight.bed.steps);
  EXPECT_EQ(resumed.bed.height, straight.bed.height);
  EXPECT_EQ(resumed.bed.level_platen_z, straight.bed.level_platen_z);
  ASSERT_EQ(resumed.curve.size(), straight.curve.size());
  for (std::size_t k = 0; k < straight.curve.size(); ++k) {
    ASSERT_EQ(resumed.curve[k].stress, straight.curve[k].stress) << "row " << k;
    ASSERT_EQ(resumed.curve[k].platen_z, straight.curve[k].platen_z) << "row " << k;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pipelines

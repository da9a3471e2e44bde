// Saved beds (`gangue compress --deposit-only`, `--from-bed`): a bed deposited once and loaded
// with other contact parameters, as `gangue calibrate`'s calibration.shared_bed does. The bed
// is re-settled under the new parameters, another sample or a running checkpoint is refused,
// and the CLI refuses option combinations that make no sense.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipelines/common/config.hpp"
#include "pipelines/compress/checkpoint.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/compression.hpp"
#include "tests/pipelines/compress/tiny_ci_run.hpp"
#include "tests/pipelines/subprocess_util.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;
using test_subprocess::slurp;
using test_subprocess::spawn;
using test_subprocess::wait_for;

const fs::path& kCiSample = tiny_ci::kSample;
const std::vector<std::string>& kTiny = tiny_ci::kOverrides;

CompressSpec spec_with(std::vector<std::string> extra) {
  std::vector<std::string> set = kTiny;
  set.insert(set.end(), extra.begin(), extra.end());
  return read_compress_spec(Config::load(kCiSample, set));
}

fs::path fresh_dir(const std::string& name) { return tiny_ci::fresh_dir("gangue_bed", name); }

TEST(SavedBed, LoadsWithTheNewParametersAfterSettlingAgainSlow) {
  const fs::path dir = fresh_dir("lib");
  const CompressSpec stiff = spec_with({});
  DepositedBed bed = deposit_bed(stiff, 7);
  RunIdentity id;
  id.config_file = kCiSample.string();
  id.seed = 7;
  const fs::path file = dir / "bed.bin";
  write_saved_bed(file, bed, id);
  const CompressCheckpoint saved = read_checkpoint(file);
  EXPECT_EQ(saved.identity.sample_hash, sample_hash(bed.run));
  EXPECT_NE(saved.identity.sample_hash, 0u);
  EXPECT_EQ(saved.identity.seed, 7u);
  EXPECT_EQ(saved.cursor.phase, RunCursor::Phase::kLoading);
  EXPECT_TRUE(saved.curve.empty());
  EXPECT_EQ(saved.bed.height, bed.run.bed.height);

  // Loaded as it was deposited: it settles again (at least deposition.min_time more) and its
  // mean surface stays where it was, within the settling of a bed stopped at 20 mm/s.
  const CompressionRun same = load_saved_bed(stiff, saved, file);
  ASSERT_TRUE(same.target_reached) << same.stop_reason;
  EXPECT_EQ(same.bed_file, file.string());
  EXPECT_EQ(same.particles.particles.size(), bed.run.particles.particles.size());
  EXPECT_GE(same.bed.steps - saved.bed.steps, std::lround(stiff.deposition.min_time / same.dt) - 1);
  EXPECT_LE(same.bed.height, saved.bed.height * 1.01);
  EXPECT_GE(same.bed.height, saved.bed.height * 0.97);
  EXPECT_EQ(same.initial_height, same.bed.height);  // H0 is the re-settled bed's

  // With particles 16 x softer the time step follows the new stiffness: the Rayleigh time
  // goes as sqrt(rho / G), so dt is 4 x longer.
  const CompressSpec soft = spec_with({"materials.gangue.youngs_modulus=\"0.9375 GPa\""});
  const CompressionRun r = load_saved_bed(soft, saved, file);
  ASSERT_TRUE(r.target_reached) << r.stop_reason;
  EXPECT_NEAR(r.dt / same.dt, 4.0, 1e-9);
  EXPECT_EQ(r.bed_file, file.string());
  fs::remove_all(dir);
}

TEST(SavedBed, AnotherSampleOrARunningCheckpointIsRefusedNamingTheFile) {
  const fs::path dir = fresh_dir("refuse");
  const CompressSpec spec = spec_with({});
  const DepositedBed bed = deposit_bed(spec, 3);
  const fs::path file = dir / "bed.bin";
  write_saved_bed(file, bed, RunIdentity{kCiSample.string(), {}, 0, 3, 0});
  const CompressCheckpoint saved = read_checkpoint(file);
  auto message = [&](const CompressSpec& s, const CompressCheckpoint& ck) {
    try {
      load_saved_bed(s, ck, file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  // More mass is another sample; so is another drum.
  std::string m = message(spec_with({"sample.mass=\"0.12 kg\""}), saved);
  EXPECT_EQ(m.rfind(file.string() + ": the bed holds another sample", 0), 0u) << m;
  m = message(spec_with({"drum.diameter=\"32 mm\""}), saved);
  EXPECT_NE(m.find("another sample"), std::string::npos) << m;
  // A checkpoint of a running test is not a bed.
  CompressCheckpoint running = saved;
  running.identity.sample_hash = 0;
  m = message(spec, running);
  EXPECT_NE(m.find("not a saved bed"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST(SavedBed, CliDepositsOnlyThenLoadsTheBedWithOverrides) {
  const fs::path dir = fresh_dir("cli");
  const fs::path log = dir / "log.txt";
  auto gangue = [&](std::vector<std::string> args) {
    args.insert(args.begin(), GANGUE_BIN);
    args.insert(args.end(), {"--threads", "1", "-q", "--set"});
    args.insert(args.end(), kTiny.begin(), kTiny.end());
    std::ofstream(log, std::ios::trunc).close();
    return wait_for(spawn(args, log));
  };
  ASSERT_EQ(gangue({"compress", kCiSample.string(), "--out", (dir / "bed").string(), "--seed", "5",
                    "--deposit-only"}),
            0)
      << slurp(log);
  EXPECT_TRUE(fs::exists(dir / "bed" / "bed.bin"));
  EXPECT_FALSE(fs::exists(dir / "bed" / "summary.json"));  // nothing was loaded
  EXPECT_FALSE(fs::exists(dir / "bed" / "checkpoint.bin"));
  const std::string bed = (dir / "bed" / "bed.bin").string();
  ASSERT_EQ(gangue({"compress", kCiSample.string(), "--out", (dir / "soft").string(), "--from-bed",
                    bed, "--set", "interactions.0.static_friction=0.6"}),
            0)
      << slurp(log);
  std::ifstream in(dir / "soft" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["bed"]["from_bed"].get<std::string>(), bed);
  EXPECT_TRUE(j["loading"]["target_reached"].get<bool>());
  // Another sample (another grading): refused before anything is written.
  EXPECT_EQ(gangue({"compress", kCiSample.string(), "--out", (dir / "other").string(), "--from-bed",
                    bed, "--set", "grading.n=0.7"}),
            1);
  EXPECT_NE(slurp(log).find("another sample"), std::string::npos) << slurp(log);
  EXPECT_FALSE(fs::exists(dir / "other"));
  EXPECT_EQ(gangue({"compress", kCiSample.string(), "--out", (dir / "both").string(), "--from-bed",
                    bed, "--deposit-only"}),
            1);
  EXPECT_NE(slurp(log).find("give one of them"), std::string::npos) << slurp(log);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pipelines

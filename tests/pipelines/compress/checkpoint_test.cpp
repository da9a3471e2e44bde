// Checkpoints and resumed runs of the compression test (issue 7): a run interrupted (in the
// deposition and in the loading phase) and resumed from its checkpoint file ends bitwise in
// the uninterrupted run's state; the file format refuses damaged or foreign files; the CLI
// survives SIGINT and SIGKILL and `gangue compress --resume` finishes the same results.
#include "pipelines/compress/checkpoint.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "pipelines/common/config.hpp"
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

CompressSpec tiny_spec() { return read_compress_spec(Config::load(kCiSample, kTiny)); }

fs::path fresh_dir(const std::string& name) { return tiny_ci::fresh_dir("gangue_ckpt", name); }

void expect_same_vec(const std::vector<dem::Vec3>& a, const std::vector<dem::Vec3>& b,
                     const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].x, b[k].x) << what << " " << k;
    ASSERT_EQ(a[k].y, b[k].y) << what << " " << k;
    ASSERT_EQ(a[k].z, b[k].z) << what << " " << k;
  }
}

void expect_bitwise_same(const CompressionRun& a, const CompressionRun& b) {
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) {
    const CurvePoint &p = a.curve[k], &q = b.curve[k];
    ASSERT_EQ(p.step, q.step) << "row " << k;
    ASSERT_EQ(p.platen_z, q.platen_z) << "row " << k;
    ASSERT_EQ(p.stress, q.stress) << "row " << k;
    ASSERT_EQ(p.stress_bottom, q.stress_bottom) << "row " << k;
    ASSERT_EQ(p.kinetic, q.kinetic) << "row " << k;
    ASSERT_EQ(p.elastic, q.elastic) << "row " << k;
    ASSERT_EQ(p.contacts, q.contacts) << "row " << k;
  }
  EXPECT_EQ(a.bed.steps, b.bed.steps);
  EXPECT_EQ(a.bed.height, b.bed.height);
  EXPECT_EQ(a.bed.porosity, b.bed.porosity);
  EXPECT_EQ(a.initial_height, b.initial_height);
  EXPECT_EQ(a.loading_steps, b.loading_steps);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  EXPECT_EQ(a.tracked, b.tracked);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    ASSERT_EQ(a.trajectory[k].step, b.trajectory[k].step) << "sample " << k;
    ASSERT_EQ(a.trajectory[k].position.z, b.trajectory[k].position.z) << "sample " << k;
    ASSERT_EQ(a.trajectory[k].max_speed, b.trajectory[k].max_speed) << "sample " << k;
  }
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
    const StateSnapshot &s = a.snapshots[k], &t = b.snapshots[k];
    EXPECT_EQ(s.label, t.label);
    EXPECT_EQ(s.step, t.step);
    expect_same_vec(s.body_pos, t.body_pos, "body_pos");
    expect_same_vec(s.body_omega, t.body_omega, "body_omega");
    expect_same_vec(s.body_contact_force, t.body_contact_force, "body_contact_force");
    ASSERT_EQ(s.contacts.size(), t.contacts.size());
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      ASSERT_EQ(s.contacts[c].force.x, t.contacts[c].force.x) << k << " " << c;
      ASSERT_EQ(s.contacts[c].force.z, t.contacts[c].force.z) << k << " " << c;
    }
  }
  ASSERT_EQ(a.animation.size(), b.animation.size());
  for (std::size_t k = 0; k < a.animation.size(); ++k) {
    EXPECT_EQ(a.animation[k].label, b.animation[k].label);
    EXPECT_EQ(a.animation[k].step, b.animation[k].step);
    expect_same_vec(a.animation[k].sphere_pos, b.animation[k].sphere_pos, "animation sphere_pos");
  }
}

/// A control that asks to stop at its `stop_at`-th checkpoint opportunity.
RunControl stop_at(const fs::path& file, int stop_at, int* polls) {
  RunControl c;
  c.checkpoint_file = file;
  c.identity.config_file = kCiSample.string();
  c.identity.seed = 11;
  c.stop_requested = [stop_at, polls] { return ++*polls >= stop_at; };
  return c;
}

// The test, at library level: straight run vs. interrupted + resumed runs. The first
// interruption falls in the deposition, the second (in the resumed run) in the loading.
TEST(CompressCheckpoint, InterruptedAndResumedRunIsBitwiseTheStraightRun) {
  CompressSpec spec = tiny_spec();
  spec.output.vtk = true;  // the loading animation frames go through the checkpoint too
  spec.output.vtk_animation_strain = 0.005;
  const CompressionRun straight = run_compression(spec, 11);
  ASSERT_TRUE(straight.target_reached) << straight.stop_reason;
  ASSERT_GT(straight.curve.size(), 10u);
  ASSERT_FALSE(straight.trajectory.empty());  // the paths are part of the resumed state
  // Frames from seating (strain 0) every 0.005 of strain, then the final state; no contacts.
  ASSERT_GE(straight.animation.size(), 3u);
  EXPECT_EQ(straight.animation.front().strain, 0.0);
  EXPECT_EQ(straight.animation.back().step, straight.snapshots.back().step);
  for (std::size_t k = 1; k + 1 < straight.animation.size(); ++k) {
    EXPECT_GE(straight.animation[k].strain, 0.005 * k - 1e-12) << k;
    EXPECT_LT(straight.animation[k].strain, 0.005 * k + 0.005) << k;
  }
  for (const StateSnapshot& f : straight.animation) {
    EXPECT_TRUE(f.contacts.empty());
    EXPECT_EQ(f.sphere_pos.size(), static_cast<std::size_t>(straight.n_spheres));
  }
  const fs::path dir = fresh_dir("lib");
  const fs::path file = dir / "checkpoint.bin";

  int polls = 0;
  const RunControl first = stop_at(file, 5, &polls);
  EXPECT_THROW(run_compression(spec, 11, {}, &first), RunInterrupted);
  CompressCheckpoint ck = read_checkpoint(file);
  EXPECT_EQ(ck.cursor.phase, RunCursor::Phase::kDeposition);
  EXPECT_GT(ck.dem.step, 0);
  EXPECT_LT(ck.dem.step, straight.bed.steps);

  polls = 0;
  // One opportunity per remaining deposition check, then one per curve row: stop 8 rows in.
  const long n_check = std::lround(spec.deposition.check_interval / straight.dt);
  const int remaining_checks = static_cast<int>((straight.bed.steps - ck.dem.step) / n_check);
  const RunControl second = stop_at(file, remaining_checks + 8, &polls);
  EXPECT_THROW(resume_compression(spec, ck, {}, &second), RunInterrupted);
  ck = read_checkpoint(file);
  ASSERT_EQ(ck.cursor.phase, RunCursor::Phase::kLoading);
  EXPECT_GT(ck.curve.size(), 1u);
  EXPECT_LT(ck.curve.size(), straight.curve.size());
  EXPECT_GE(ck.animation.size(), 1u);  // at least the frame at seating

  polls = 0;
  const RunControl never = stop_at(file, 1 << 30, &polls);
  const CompressionRun resumed = resume_compression(spec, ck, {}, &never);
  expect_bitwise_same(straight, resumed);
  fs::remove_all(dir);
}

// Under stress control a run interrupted during the servo's hold and resumed is bitwise the
// straight run: the servo's speed is in the checkpoint, its target a function of time.
TEST(CompressCheckpoint, AStressControlledRunResumesBitwiseDuringTheHold) {
  CompressSpec spec = tiny_spec();
  spec.loading.control = LoadControl::kStress;
  spec.loading.program = {{0.2e6, 0.01, 0.0}};
  validate(spec);
  const CompressionRun straight = run_compression(spec, 11);
  ASSERT_TRUE(straight.target_reached) << straight.stop_reason;
  const fs::path dir = fresh_dir("servo");
  const fs::path file = dir / "checkpoint.bin";
  // One opportunity per deposition check but the last, then one per row (approach included).
  const long n_check = std::lround(spec.deposition.check_interval / straight.dt);
  const int checks = static_cast<int>(straight.bed.steps / n_check) - 1;
  int polls = 0;
  const RunControl first =
      stop_at(file, checks + static_cast<int>(3 * straight.curve.size() / 4), &polls);
  EXPECT_THROW(run_compression(spec, 11, {}, &first), RunInterrupted);
  const CompressCheckpoint ck = read_checkpoint(file);
  ASSERT_EQ(ck.cursor.phase, RunCursor::Phase::kLoading);
  ASSERT_TRUE(ck.cursor.seated);
  EXPECT_LT(ck.curve.size(), straight.curve.size());
  polls = 0;
  const RunControl never = stop_at(file, 1 << 30, &polls);
  const CompressionRun resumed = resume_compression(spec, ck, {}, &never);
  expect_bitwise_same(straight, resumed);
  for (std::size_t k = 0; k < straight.curve.size(); ++k)
    ASSERT_EQ(straight.curve[k].target_stress, resumed.curve[k].target_stress) << "row " << k;
  fs::remove_all(dir);
}

// Periodic checkpoints (by step count) do not perturb the run.
TEST(CompressCheckpoint, PeriodicCheckpointsLeaveTheRunUnchanged) {
  CompressSpec spec = tiny_spec();
  const CompressionRun straight = run_compression(spec, 11);
  spec.checkpoint.step_interval = 5000;
  const fs::path dir = fresh_dir("periodic");
  RunControl c;
  c.checkpoint_file = dir / "checkpoint.bin";
  const CompressionRun periodic = run_compression(spec, 11, {}, &c);
  ASSERT_TRUE(fs::exists(c.checkpoint_file));
  expect_bitwise_same(straight, periodic);
  // The last one is from the loading phase and holds the rows so far.
  const CompressCheckpoint ck = read_checkpoint(c.checkpoint_file);
  EXPECT_EQ(ck.cursor.phase, RunCursor::Phase::kLoading);
  EXPECT_GE(ck.curve.size(), 2u);
  fs::remove_all(dir);
}

TEST(CompressCheckpoint, FileRoundTripAndDamagedFilesAreRefused) {
  CompressCheckpoint ck;
  ck.identity = {"/x/ci.toml", {"a=1", "b=\"2 mm\""}, 0x1234, 99};
  ck.cursor.phase = RunCursor::Phase::kLoading;
  ck.cursor.next_snapshot = 0.008;
  ck.dem.time = 0.5;
  ck.dem.step = 1234;
  ck.dem.pos = {{1, 2, 3}, {4, 5, 6}};
  ck.dem.quat = {{1, 0, 0, 0}, {0, 1, 0, 0}};
  ck.dem.pair_i = {0};
  ck.dem.pair_j = {1};
  ck.dem.pair_spring = {{1e-6, 0, 0}};
  ck.curve.resize(3);
  ck.curve[2].stress = 1.5e6;
  ck.snapshots.resize(1);
  ck.snapshots[0].label = "initial";
  ck.snapshots[0].contacts.resize(2);
  ck.snapshots[0].contacts[1].force = {0, 0, 7};
  ck.warnings = {"w1"};
  const fs::path dir = fresh_dir("format");
  const fs::path file = dir / "checkpoint.bin";
  write_checkpoint(file, ck);
  const CompressCheckpoint back = read_checkpoint(file);
  EXPECT_EQ(back.identity.config_file, ck.identity.config_file);
  EXPECT_EQ(back.identity.overrides, ck.identity.overrides);
  EXPECT_EQ(back.identity.config_hash, 0x1234u);
  EXPECT_EQ(back.identity.seed, 99u);
  EXPECT_EQ(back.cursor.next_snapshot, 0.008);
  EXPECT_EQ(back.dem.step, 1234);
  EXPECT_EQ(back.dem.pos[1].y, 5);
  EXPECT_EQ(back.dem.quat[1].x, 1);
  EXPECT_EQ(back.dem.pair_spring[0].x, 1e-6);
  EXPECT_EQ(back.curve[2].stress, 1.5e6);
  EXPECT_EQ(back.snapshots[0].label, "initial");
  EXPECT_EQ(back.snapshots[0].contacts[1].force.z, 7);
  EXPECT_EQ(back.warnings, ck.warnings);
  // No temporary is left beside it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);

  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    bytes = s.str();
  }
  auto message_for = [&](const std::string& content) {
    const fs::path bad = dir / "bad.bin";
    std::ofstream(bad, std::ios::binary) << content;
    try {
      read_checkpoint(bad);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string truncated = message_for(bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(truncated.find("bad.bin"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("corrupt"), std::string::npos) << truncated;
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x20;
  EXPECT_NE(message_for(flipped).find("checksum"), std::string::npos) << message_for(flipped);
  EXPECT_NE(message_for("stress,strain\n1,2\n").find("not a gangue compress checkpoint"),
            std::string::npos);
  EXPECT_NE(message_for("").find("not a gangue"), std::string::npos);
  EXPECT_THROW(read_checkpoint(dir / "missing.bin"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(CompressCheckpoint, IntervalKeysAreCheckedWithUnits) {
  const CompressSpec d = tiny_spec();
  EXPECT_EQ(d.checkpoint.wall_interval, 600);
  EXPECT_EQ(d.checkpoint.step_interval, 0);
  std::vector<std::string> o = kTiny;
  o.push_back("checkpoint.wall_interval=\"5 min\"");
  EXPECT_EQ(read_compress_spec(Config::load(kCiSample, o)).checkpoint.wall_interval, 300);
  auto message = [&](const std::string& set) {
    std::vector<std::string> v = kTiny;
    v.push_back(set);
    try {
      read_compress_spec(Config::load(kCiSample, v));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string neg = message("checkpoint.wall_interval=\"-1 s\"");
  EXPECT_NE(neg.find("checkpoint.wall_interval"), std::string::npos) << neg;
  EXPECT_NE(neg.find("--set 'checkpoint.wall_interval=\"-1 s\"'"), std::string::npos) << neg;
  const std::string unit = message("checkpoint.wall_interval=\"3 mm\"");
  EXPECT_NE(unit.find("checkpoint.wall_interval"), std::string::npos) << unit;
  EXPECT_NE(message("checkpoint.step_interval=-5").find("checkpoint.step_interval"),
            std::string::npos);
  EXPECT_NE(message("checkpoint.every=5").find("checkpoint.every"), std::string::npos);
}

// --- the command line -----------------------------------------------------------------------

std::vector<std::string> compress_args(const fs::path& out, bool periodic) {
  std::vector<std::string> a = {
      GANGUE_BIN, "compress", kCiSample.string(), "--out", out.string(), "--threads",
      "1",        "-q",       "--seed",           "5",     "--set"};
  a.insert(a.end(), kTiny.begin(), kTiny.end());
  if (periodic) a.push_back("checkpoint.step_interval=4000");
  return a;
}

/// Starts a run, waits until its first checkpoint file exists, then sends `sig`.
int interrupt_after_first_checkpoint(const fs::path& out, int sig, const fs::path& log) {
  const pid_t pid = spawn(compress_args(out, true), log);
  EXPECT_GT(pid, 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "checkpoint.bin") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, sig);
  return wait_for(pid);
}

TEST(CompressCheckpoint, CliSurvivesSigintAndSigkillAndResumesToTheSameResultsSlow) {
  const fs::path dir = fresh_dir("cli");
  const fs::path log = dir / "log.txt";
  // Straight run (periodic checkpoints on too: they must not change anything).
  ASSERT_EQ(wait_for(spawn(compress_args(dir / "straight", true), log)), 0) << slurp(log);
  EXPECT_FALSE(fs::exists(dir / "straight" / "checkpoint.bin")) << "removed once complete";
  const std::string expected = slurp(dir / "straight" / "stress_strain.csv");
  ASSERT_GT(expected.size(), 200u);

  for (int sig : {SIGINT, SIGKILL}) {
    const fs::path out = dir / (sig == SIGINT ? "int" : "kill");
    const int rc = interrupt_after_first_checkpoint(out, sig, log);
    if (rc == 0) {  // finished before the signal landed: nothing to resume, nothing lost
      EXPECT_EQ(slurp(out / "stress_strain.csv"), expected);
      continue;
    }
    EXPECT_EQ(rc, 128 + sig) << slurp(log);
    ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));
    EXPECT_FALSE(fs::exists(out / "stress_strain.csv")) << "no partial results";
    if (sig == SIGINT) {
      EXPECT_NE(slurp(log).find("gangue compress --resume " + out.string()), std::string::npos)
          << slurp(log);
    }
    // --resume refuses --set and a config beside it.
    EXPECT_NE(
        wait_for(spawn({GANGUE_BIN, "compress", "--resume", out.string(), "--set", "a=1"}, log)),
        0);
    ASSERT_EQ(wait_for(spawn(
                  {GANGUE_BIN, "compress", "--resume", out.string(), "--threads", "1", "-q"}, log)),
              0)
        << slurp(log);
    EXPECT_EQ(slurp(out / "stress_strain.csv"), expected) << "signal " << sig;
    EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));
  }
  // Nothing to resume in a finished folder: a clear message.
  std::ofstream(log, std::ios::trunc).close();
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "compress", "--resume", (dir / "straight").string()}, log)),
            1);
  EXPECT_NE(slurp(log).find("no checkpoint to resume"), std::string::npos) << slurp(log);
  fs::remove_all(dir);
}

// A checkpoint whose configuration file changed since is refused, naming the file.
TEST(CompressCheckpoint, ResumeRefusesAChangedConfiguration) {
  const fs::path dir = fresh_dir("changed");
  const fs::path cfg = dir / "ci.toml";
  fs::copy_file(kCiSample, cfg);
  const fs::path log = dir / "log.txt";
  std::vector<std::string> args = {
      GANGUE_BIN,  "compress", cfg.string(), "--out", (dir / "out").string(),
      "--threads", "1",        "-q",         "--set"};
  args.insert(args.end(), kTiny.begin(), kTiny.end());
  args.push_back("checkpoint.step_interval=4000");
  const pid_t pid = spawn(args, log);
  while (!fs::exists(dir / "out" / "checkpoint.bin")) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) GTEST_SKIP() << "run ended first";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  wait_for(pid);
  std::ofstream(cfg, std::ios::app) << "\n# edited\n[checkpoint]\nwall_interval = 60\n";
  std::ofstream(log, std::ios::trunc).close();
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "compress", "--resume", (dir / "out").string()}, log)), 1);
  const std::string msg = slurp(log);
  EXPECT_NE(msg.find(cfg.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("configuration changed"), std::string::npos) << msg;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pipelines

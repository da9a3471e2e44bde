// gangue calibrate: the target error and objective, the calibration file's checks, the
// evaluations table, and whole calibrations on the tiny sample (resume; identifiability).
#include "pipelines/calibrate/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pipelines/common/config.hpp"
#include "pipelines/compress/analysis.hpp"
#include "tests/pipelines/subprocess_util.hpp"

namespace pipelines {
namespace {
namespace fs = std::filesystem;

const std::string kTiny = std::string(GANGUE_SOURCE_DIR) + "/samples/calibrate/tiny.toml";

/// A calibration file of one parameter and one target on the tiny sample, then `extra`.
std::string cal_text(const std::string& extra) {
  return "[calibration]\nconfig = '" + kTiny +
         "'\nbudget = 3\n"
         "[[parameters]]\nkey = 'materials.gangue.youngs_modulus'\n"
         "min = '20 MPa'\nmax = '200 MPa'\nscale = 'log'\n"
         "[[targets]]\nname = 'lab'\nstress = ['0.1 MPa', '0.3 MPa']\n"
         "strain = [0.1, 0.2]\n" +
         extra;
}

CalibrationSpec spec_of(const std::string& extra) {
  return read_calibration_spec(Config::parse(cal_text(extra), "cal.toml"));
}

TEST(Calibration, CurveErrorIsTheRelativeRmsStrainErrorAtTheTargetStresses) {
  // A straight curve sigma = 2 MPa x strain, up to 0.5 MPa.
  std::vector<std::pair<double, double>> sim;
  for (int i = 0; i <= 25; ++i) sim.push_back({2e6 * 0.01 * i, 0.01 * i});
  CurveTarget t{"t", {{0.1e6, 0.05}, {0.4e6, 0.25}}, 1.0};
  // At 0.1 MPa the run has strain 0.05 (exact), at 0.4 MPa 0.2 (target 0.25: -20 %).
  EXPECT_NEAR(curve_error(sim, t), std::sqrt((0.0 + 0.04) / 2), 1e-12);
  // Past the last row (0.5 MPa at 0.25): secant extrapolation, 1 MPa -> 0.5.
  EXPECT_NEAR(strain_at_stress_or_secant(sim, 1e6), 0.5, 1e-12);
  CurveTarget far{"far", {{1e6, 0.25}}, 1.0};
  EXPECT_NEAR(curve_error(sim, far), 1.0, 1e-12);
  EXPECT_THROW(curve_error(std::vector<std::pair<double, double>>{}, t), std::invalid_argument);
  // Replicates: strains averaged first. A second run twice as soft (strain 0.1 at 0.1 MPa,
  // 0.4 at 0.4 MPa) makes the mean 0.075 and 0.3: errors +50 % and +20 %.
  std::vector<std::pair<double, double>> soft;
  for (const auto& [sig, eps] : sim) soft.push_back({sig, 2 * eps});
  EXPECT_NEAR(curve_error({sim, soft}, t), std::sqrt((0.25 + 0.04) / 2), 1e-12);
}

TEST(Calibration, ObjectiveIsTheWeightedMeanOfSquaredErrors) {
  const std::vector<CurveTarget> targets{{"a", {{1, 1}}, 1.0}, {"b", {{1, 1}}, 3.0}};
  EXPECT_NEAR(calibration_objective({0.1, 0.2}, targets), (0.01 + 3 * 0.04) / 4, 1e-15);
}

/// The message of read_calibration_spec refusing cal_text(extra) with `overrides`.
std::string refusal(const std::vector<std::string>& overrides, const std::string& extra = "") {
  try {
    read_calibration_spec(Config::parse(cal_text(extra), "cal.toml", overrides));
  } catch (const std::invalid_argument& e) {  // ConfigError, or executor.kind's refusal
    return e.what();
  }
  return "(accepted)";
}

TEST(Calibration, AWholeTableErrorCausedByAnOverrideNamesTheOverride) {
  // Issue 17: the user has to look at the command line, not at cal.toml.
  const std::string too_high = "targets.0.stress=['0.1 MPa', '900 MPa']";
  std::string m = refusal({too_high});
  EXPECT_EQ(m.rfind("--set '" + too_high + "': the targets go up to 900 MPa", 0), 0u) << m;
  m = refusal({"parameters=[]"});
  EXPECT_EQ(m.rfind("--set 'parameters=[]': no [[parameters]]", 0), 0u) << m;
  m = refusal({"targets=[]"});
  EXPECT_EQ(m.rfind("--set 'targets=[]': no [[targets]]", 0), 0u) << m;
  m = refusal({"executor.kind='pbs'"});
  EXPECT_EQ(m.rfind("--set 'executor.kind='pbs'': key 'executor.kind'", 0), 0u) << m;
  m = refusal({"calibration={budget=3}"});
  EXPECT_EQ(m.rfind("--set 'calibration={budget=3}': missing key 'calibration.config'", 0), 0u)
      << m;
  // The same rules broken in the file name the file.
  m = refusal({}, "[[targets]]\nstress = ['900 MPa']\nstrain = [0.3]\n");
  EXPECT_EQ(m.rfind("cal.toml: the targets go up to 900 MPa", 0), 0u) << m;
  m = refusal({}, "[executor]\nkind = 'pbs'\n");
  EXPECT_EQ(m.rfind("cal.toml: key 'executor.kind'", 0), 0u) << m;
}

TEST(Calibration, FileIsReadWithUnitsAndScales) {
  const CalibrationSpec s = spec_of("");
  ASSERT_EQ(s.parameters.size(), 1u);
  EXPECT_DOUBLE_EQ(s.parameters[0].min, 20e6);
  EXPECT_DOUBLE_EQ(s.parameters[0].max, 200e6);
  EXPECT_EQ(s.parameters[0].scale, ParameterScale::kLog);
  ASSERT_EQ(s.targets.size(), 1u);
  EXPECT_DOUBLE_EQ(s.targets[0].points[1].first, 0.3e6);
  EXPECT_EQ(s.executor.kind, ExecutorKind::kLocal);
}

TEST(Calibration, BadFilesAreRefusedNamingTheKey) {
  auto message = [](const std::string& extra) {
    try {
      spec_of(extra);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("[executor]\nkind = 'pbs'\n").find("executor.kind"), std::string::npos);
  EXPECT_NE(message("[[targets]]\ntype = 'repose'\n").find("needs 'angle'"), std::string::npos);
  EXPECT_NE(message("[[targets]]\nstress = ['1 MPa']\nstrain = [0.1]\n").find("0.4 MPa"),
            std::string::npos);
  EXPECT_NE(message("[[parameters]]\nkey = 'materials.gangue.frcition'\nmin = 0.1\nmax = 0.5\n")
                .find("frcition"),
            std::string::npos);
  EXPECT_NE(
      message("[[parameters]]\nkey = 'materials.gangue.poisson_ratio'\nmin = 0.3\nmax = 0.2\n")
          .find("parameters.1.max"),
      std::string::npos);
  EXPECT_NE(message("[calibration.typo]\nx = 1\n").find("typo"), std::string::npos);
}

const std::string kRepose = std::string(GANGUE_SOURCE_DIR) + "/samples/repose/ci.toml";

TEST(Calibration, AngleErrorAndObjectiveWithAReposeTarget) {
  const ReposeTarget angle{"heap", 0.5, 2.0, kRepose, {}};
  EXPECT_NEAR(angle_error({0.55, 0.45, 0.53}, angle), (0.51 - 0.5) / 0.5, 1e-14);
  EXPECT_THROW(angle_error({}, angle), std::invalid_argument);
  const std::vector<CurveTarget> curves{{"a", {{1, 1}}, 1.0}};
  // Curve errors first, then the angle's: (1 * 0.1^2 + 2 * 0.3^2) / 3.
  EXPECT_NEAR(calibration_objective({0.1, 0.3}, curves, {angle}), (0.01 + 2 * 0.09) / 3, 1e-15);
}

TEST(Calibration, ReposeTargetIsReadAndItsConfigurationChecked) {
  const CalibrationSpec s = spec_of(
      "[[targets]]\ntype = 'repose'\nname = 'heap'\nangle = '32 deg'\n"
      "weight = 0.5\nconfig = '" +
      kRepose +
      "'\n"
      "set = ['sample.mass=\"0.05 kg\"']\n");
  ASSERT_EQ(s.targets.size(), 1u);
  ASSERT_EQ(s.repose_targets.size(), 1u);
  EXPECT_NEAR(s.repose_targets[0].angle, 32 * std::acos(-1.0) / 180, 1e-15);
  EXPECT_DOUBLE_EQ(s.repose_targets[0].weight, 0.5);
  EXPECT_EQ(s.repose_targets[0].set.size(), 1u);
  auto message = [](const std::string& extra) {
    try {
      spec_of(extra);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "[[targets]]\ntype = 'repose'\nconfig = '" + kRepose + "'\n";
  EXPECT_NE(message(head + "angle = '95 deg'\n").find("targets.1.angle"), std::string::npos);
  EXPECT_NE(message(head + "angle = '30 mm'\n").find("targets.1.angle"), std::string::npos);
  EXPECT_NE(message(head + "angle = '30 deg'\nstress = ['0.1 MPa']\n").find("targets.1.stress"),
            std::string::npos);
  EXPECT_NE(message("[[targets]]\ntype = 'repose'\nangle = '30 deg'\nconfig = 'nope.toml'\n")
                .find("targets.1.config"),
            std::string::npos);
  // A searched key the repose configuration does not have is refused, naming the target.
  const std::string m = message(head +
                                "name = 'heap'\nangle = '30 deg'\n[[parameters]]\n"
                                "key = 'compression.rate'\nmin = 0.05\nmax = 0.2\n");
  EXPECT_NE(m.find("repose configuration of target 'heap'"), std::string::npos) << m;
  EXPECT_NE(m.find("compression"), std::string::npos) << m;
}

TEST(Calibration, EvaluationsTableReadsBackWhatWasWritten) {
  const CalibrationSpec s = spec_of("");
  std::vector<Evaluation> ev(2);
  ev[0] = {1, {5.0e7}, 0.01, {0.1}, "ok", 6.5, "eval_0001"};
  ev[1] = {2, {1.2345678901234567e8}, 2.0, {std::nan("")}, "failed", 0, "eval_0002"};
  const fs::path f = fs::temp_directory_path() / ("gangue_evals_" + std::to_string(getpid()));
  { std::ofstream(f) << evaluations_csv(ev, s); }
  const std::vector<Evaluation> back = read_evaluations_csv(f, s);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].values[0], 1.2345678901234567e8);  // full precision: resumes exactly
  EXPECT_EQ(back[1].status, "failed");
  EXPECT_TRUE(std::isnan(back[1].errors[0]));
  EXPECT_EQ(back[0].run_dir, "eval_0001");
  // Another calibration's table is refused.
  CalibrationSpec other = s;
  other.parameters[0].key = "interactions.0.static_friction";
  EXPECT_THROW(read_evaluations_csv(f, other), std::invalid_argument);
  fs::remove(f);
}

/// Runs `gangue calibrate` and returns its exit status; output appended to `log`.
int run_calibrate(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{GANGUE_BIN, "calibrate"};
  argv.insert(argv.end(), args.begin(), args.end());
  return test_subprocess::wait_for(test_subprocess::spawn(argv, log));
}

// Every shipped calibration (samples/calibrate/*.toml with a [calibration] table) passes
// --check: its test and repose configurations load and every bound is accepted by both; the
// summary counts the angle-of-repose targets beside the curves.
TEST(CalibrateCli, EveryShippedCalibrationPassesCheck) {
  const fs::path log =
      fs::temp_directory_path() / ("gangue_calib_check_" + std::to_string(getpid()));
  int checked = 0;
  for (const auto& e : fs::directory_iterator(fs::path(GANGUE_SOURCE_DIR) / "samples/calibrate")) {
    if (e.path().extension() != ".toml") continue;
    std::ifstream f(e.path());
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (text.find("[calibration]") == std::string::npos) continue;  // a test config (tiny.toml)
    EXPECT_EQ(run_calibrate({e.path().string(), "--check"}, log), 0)
        << e.path() << ": " << test_subprocess::slurp(log);
    const std::string out = test_subprocess::slurp(log);
    EXPECT_NE(out.find(": valid"), std::string::npos) << out;
    if (e.path().filename() == "identify_angle.toml") {
      EXPECT_NE(out.find("3 parameter(s), 1 curve target(s) and 1 angle-of-repose target(s)"),
                std::string::npos)
          << out;
    }
    ++checked;
  }
  EXPECT_GE(checked, 3);
  fs::remove(log);
}

/// A fresh folder holding cal.toml: the tiny sample at 0.03 kg, budget 2 in one batch of 2,
/// two local jobs, E searched in 20-200 MPa (log) against a two-point curve; `calibration_extra`
/// goes into the [calibration] table.
fs::path tiny_calibration(const std::string& name, const std::string& calibration_extra) {
  const fs::path d =
      fs::temp_directory_path() / ("gangue_calib_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream f(d / "cal.toml");
  f << "[calibration]\nconfig = '" << kTiny << "'\nbudget = 2\nbatch = 2\n"
    << calibration_extra << "set = ['sample.mass=\"0.03 kg\"']\n"
    << "[executor]\njobs = 2\n"
    << "[[parameters]]\nkey = 'materials.gangue.youngs_modulus'\nmin = '20 MPa'\n"
    << "max = '200 MPa'\nscale = 'log'\n"
    << "[[targets]]\nname = 'lab'\nstress = ['0.1 MPa', '0.2 MPa']\nstrain = [0.15, 0.2]\n";
  return d;
}

TEST(CalibrateCli, ResumedCalibrationNeverRerunsAFinishedEvaluationSlow) {
  const fs::path d = tiny_calibration("resume", "");
  const fs::path out = d / "out", log = d / "log.txt";
  ASSERT_EQ(run_calibrate({(d / "cal.toml").string(), "--out", out.string()}, log), 0)
      << test_subprocess::slurp(log);
  const auto mtime = fs::last_write_time(out / "eval_0001" / "summary.json");
  const std::string first = test_subprocess::slurp(out / "evaluations.csv");
  // The same budget again: nothing runs. A larger one: only the new evaluation runs.
  ASSERT_EQ(run_calibrate({(d / "cal.toml").string(), "--out", out.string()}, log), 0);
  EXPECT_NE(test_subprocess::slurp(log).find("(0 run now)"), std::string::npos);
  EXPECT_EQ(test_subprocess::slurp(out / "evaluations.csv"), first);
  ASSERT_EQ(run_calibrate({(d / "cal.toml").string(), "--out", out.string(), "--budget", "3"}, log),
            0);
  EXPECT_NE(test_subprocess::slurp(log).find("3 evaluations (1 run now)"), std::string::npos)
      << test_subprocess::slurp(log);
  EXPECT_EQ(fs::last_write_time(out / "eval_0001" / "summary.json"), mtime);
  EXPECT_EQ(test_subprocess::slurp(out / "evaluations.csv").rfind(first, 0), 0u)
      << "the first rows changed";
  EXPECT_TRUE(fs::exists(out / "eval_0003" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "eval_0004"));
  // calibration.json has what the checks read.
  std::ifstream in(out / "calibration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["evaluations"].get<int>(), 3);
  EXPECT_TRUE(j["best"].contains("materials.gangue.youngs_modulus"));
  EXPECT_TRUE(j["objective"].is_number());
  ASSERT_EQ(j["targets"].size(), 1u);
  EXPECT_TRUE(j["targets"][0]["error"].is_number());
  for (const char* f : {"best.toml", "convergence.png", "best_curve.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // best.toml is a ready configuration: it loads and holds the best modulus.
  const Config best = Config::load(out / "best.toml", {});
  EXPECT_DOUBLE_EQ(best.number("materials.gangue.youngs_modulus", Unit::kPressure),
                   j["best"]["materials.gangue.youngs_modulus"].get<double>());
  // Another calibration in the same folder is refused.
  {
    std::ofstream f(d / "cal.toml", std::ios::app);
    f << "[[targets]]\nname = 'other'\nstress = ['0.3 MPa']\nstrain = [0.25]\n";
  }
  EXPECT_NE(run_calibrate({(d / "cal.toml").string(), "--out", out.string()}, log), 0);
  EXPECT_NE(test_subprocess::slurp(log).find("another calibration"), std::string::npos);
  fs::remove_all(d);
}

// calibration.shared_bed: one bed per seed is deposited once (beds/seed_<s>/bed.bin, with the
// fixed overrides only) and every evaluation loads it with its own parameters; a resumed
// calibration deposits nothing again. A parameter of the sample itself is refused.
TEST(CalibrateCli, ASharedBedIsDepositedOnceAndLoadedByEveryEvaluationSlow) {
  try {
    read_calibration_spec(Config::parse(
        cal_text("[[parameters]]\nkey = 'sample.mass'\nmin = '0.05 kg'\nmax = '0.1 kg'\n"),
        "cal.toml", {"calibration.shared_bed=true"}));
    ADD_FAILURE() << "a sample parameter with a shared bed was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameters.1.key"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("shared_bed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(spec_of("").shared_bed == false);

  const fs::path d = tiny_calibration("bed", "shared_bed = true\nseeds = [1, 2]\n");
  const fs::path out = d / "out", log = d / "log.txt";
  ASSERT_EQ(run_calibrate({(d / "cal.toml").string(), "--out", out.string()}, log), 0)
      << test_subprocess::slurp(log);
  for (const char* seed : {"seed_1", "seed_2"}) {
    const fs::path bed = out / "beds" / seed / "bed.bin";
    ASSERT_TRUE(fs::exists(bed)) << bed;
    // The bed was made with the fixed overrides, not with an evaluation's parameters.
    const Config made = Config::load(out / "beds" / seed / "config.resolved.toml", {});
    EXPECT_DOUBLE_EQ(made.number("sample.mass", Unit::kMass), 0.03);
    EXPECT_DOUBLE_EQ(made.number("materials.gangue.youngs_modulus", Unit::kPressure), 50e6);
    for (const char* ev : {"eval_0001", "eval_0002"}) {
      std::ifstream in(out / ev / seed / "summary.json");
      const nlohmann::json j = nlohmann::json::parse(in);
      EXPECT_EQ(fs::path(j["bed"]["from_bed"].get<std::string>()), fs::absolute(bed)) << ev;
      // Each evaluation's own modulus is in its run.
      const Config used = Config::load(out / ev / seed / "config.resolved.toml", {});
      std::ifstream pin(out / ev / "parameters.json");
      const nlohmann::json p = nlohmann::json::parse(pin);
      EXPECT_NEAR(used.number("materials.gangue.youngs_modulus", Unit::kPressure),
                  p["materials.gangue.youngs_modulus"].get<double>(), 1.0);
    }
  }
  const auto bed_time = fs::last_write_time(out / "beds" / "seed_1" / "bed.bin");
  ASSERT_EQ(run_calibrate({(d / "cal.toml").string(), "--out", out.string(), "--budget", "3"}, log),
            0)
      << test_subprocess::slurp(log);
  EXPECT_EQ(test_subprocess::slurp(log).find("depositing 1 shared bed"), std::string::npos);
  EXPECT_EQ(fs::last_write_time(out / "beds" / "seed_1" / "bed.bin"), bed_time);
  EXPECT_TRUE(fs::exists(out / "eval_0003" / "seed_2" / "summary.json"));
  fs::remove_all(d);
}

TEST(CalibrateCli, AReposeTargetRunsGangueReposeBesideEachEvaluationSlow) {
  const fs::path d =
      fs::temp_directory_path() / ("gangue_calib_repose_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  {
    std::ofstream f(d / "cal.toml");
    f << "[calibration]\nconfig = '" << kTiny << "'\nbudget = 2\nbatch = 2\n"
      << "set = ['sample.mass=\"0.03 kg\"']\n"
      << "[executor]\njobs = 2\n"
      << "[[parameters]]\nkey = 'interactions.0.static_friction'\nmin = 0.3\nmax = 0.6\n"
      << "[[targets]]\nname = 'lab'\nstress = ['0.1 MPa', '0.2 MPa']\nstrain = [0.15, 0.2]\n"
      << "[[targets]]\ntype = 'repose'\nname = 'heap'\nangle = '30 deg'\nconfig = '" << kRepose
      << "'\nset = ['sample.mass=\"0.05 kg\"', 'cylinder.lift_speed=\"0.3 m/s\"']\n";
  }
  const fs::path out = d / "out", log = d / "log.txt";
  ASSERT_EQ(run_calibrate({(d / "cal.toml").string(), "--out", out.string()}, log), 0)
      << test_subprocess::slurp(log);
  EXPECT_NE(test_subprocess::slurp(log).find("target 'heap': relative angle error"),
            std::string::npos)
      << test_subprocess::slurp(log);
  for (const char* e : {"eval_0001", "eval_0002"}) {
    EXPECT_TRUE(fs::exists(out / e / "summary.json")) << e;
    EXPECT_TRUE(fs::exists(out / e / "repose_1" / "summary.json")) << e;
  }
  // The repose run took the evaluation's friction.
  const nlohmann::json p =
      nlohmann::json::parse(std::ifstream(out / "eval_0001" / "parameters.json"));
  const Config used = Config::load(out / "eval_0001" / "repose_1" / "config.resolved.toml", {});
  EXPECT_DOUBLE_EQ(used.number("interactions.0.static_friction", Unit::kNone),
                   p["interactions.0.static_friction"].get<double>());
  const std::string csv = test_subprocess::slurp(out / "evaluations.csv");
  EXPECT_NE(csv.find(",error:lab,error:heap,"), std::string::npos) << csv;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / "calibration.json"));
  ASSERT_EQ(j["targets"].size(), 2u);
  EXPECT_EQ(j["targets"][1]["type"], "repose");
  EXPECT_NEAR(j["targets"][1]["angle_deg"].get<double>(), 30.0, 1e-9);
  const double best_angle = j["targets"][1]["angle_best_deg"].get<double>();
  EXPECT_GT(best_angle, 5.0);
  EXPECT_LT(best_angle, 60.0);
  EXPECT_NEAR(j["targets"][1]["error"].get<double>(), (best_angle - 30.0) / 30.0, 1e-9);
  fs::remove_all(d);
}

}  // namespace
}  // namespace pipelines

namespace pipelines {
namespace {

/// Mean strain of several runs at each stress.
std::vector<double> mean_strains(const std::vector<fs::path>& runs,
                                 const std::vector<double>& sig) {
  std::vector<std::vector<std::pair<double, double>>> sims;
  for (const fs::path& r : runs) sims.push_back(read_experimental_csv(r / "stress_strain.csv"));
  std::vector<double> out;
  for (double s : sig) out.push_back(mean_strain_at(sims, s));
  return out;
}

// Issue 15 item 4: a target made by gangue itself at known (E, mu) = (50 MPa, 0.44) (the
// tiny sample's values; mean of three packings, seeds 4-6), calibrated from bounds not centred
// on them (E in [20, 200] MPa log: centre 63 MPa; mu in [0.2, 0.9]: centre 0.55) with
// three other packings per evaluation (seeds 1-3). The packing noise sets a floor: the true
// parameters themselves miss the target by the objective f_true. The optimizer must get below
// it, E must come out within 30 %, and mu is NOT identifiable from one curve: parameter sets
// that fit as well as the truth span a wide range of mu (E and mu trade off). The measured
// figures are in docs/calibration.md.
TEST(CalibrateCli, IdentifiabilityOfStiffnessAndFrictionOnTheTinySampleSlow) {
  const fs::path d = fs::temp_directory_path() / ("gangue_calib_ident_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path log = d / "log.txt";
  const std::vector<double> sig{0.05e6, 0.1e6, 0.15e6, 0.2e6, 0.25e6, 0.3e6, 0.35e6, 0.4e6};
  auto runs_at = [&](const std::string& name, std::vector<int> seeds) {
    std::vector<pid_t> pids;
    std::vector<fs::path> dirs;
    for (int s : seeds) {
      dirs.push_back(d / (name + std::to_string(s)));
      pids.push_back(
          test_subprocess::spawn({GANGUE_BIN, "compress", kTiny, "--out", dirs.back().string(),
                                  "--seed", std::to_string(s), "--threads", "1", "-q"},
                                 log));
    }
    for (pid_t p : pids) EXPECT_EQ(test_subprocess::wait_for(p), 0) << test_subprocess::slurp(log);
    return dirs;
  };
  const std::vector<double> target = mean_strains(runs_at("target_seed", {4, 5, 6}), sig);
  // Rounded to 1e-4, as a lab would report it (and as docs/calibration.md's run used).
  std::vector<double> rounded;
  for (double e : target) rounded.push_back(std::round(e * 1e4) * 1e-4);
  const std::vector<fs::path> truth_runs = runs_at("truth_seed", {1, 2, 3});

  {
    std::ofstream f(d / "cal.toml");
    f << "[calibration]\nconfig = '" << kTiny << "'\nbudget = 8\nbatch = 2\nseeds = [1, 2, 3]\n"
      << "[executor]\njobs = 2\n"
      << "[[parameters]]\nkey = 'materials.gangue.youngs_modulus'\nmin = '20 MPa'\n"
      << "max = '200 MPa'\nscale = 'log'\n"
      << "[[parameters]]\nkey = 'interactions.0.static_friction'\nmin = 0.2\nmax = 0.9\n"
      << "[[targets]]\nname = 'truth'\nstress = [";
    for (std::size_t i = 0; i < sig.size(); ++i)
      f << (i ? ", " : "") << "'" << sig[i] * 1e-6 << " MPa'";
    f << "]\nstrain = [";
    for (std::size_t i = 0; i < sig.size(); ++i)
      f << (i ? ", " : "") << std::fixed << std::setprecision(4) << rounded[i];
    f << "]\n";
  }
  const CalibrationSpec spec = read_calibration_spec(Config::load(d / "cal.toml", {}));
  std::vector<std::vector<std::pair<double, double>>> truth;
  for (const fs::path& r : truth_runs)
    truth.push_back(read_experimental_csv(r / "stress_strain.csv"));
  const double f_true = std::pow(curve_error(truth, spec.targets[0]), 2);
  const fs::path out = d / "out";
  ASSERT_EQ(run_calibrate({(d / "cal.toml").string(), "--out", out.string(), "-q"}, log), 0)
      << test_subprocess::slurp(log);
  std::ifstream in(out / "calibration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const double e_best = j["best"]["materials.gangue.youngs_modulus"].get<double>();
  const double mu_best = j["best"]["interactions.0.static_friction"].get<double>();
  const double f_best = j["objective"].get<double>();
  EXPECT_LE(f_best, f_true) << "the optimizer did not reach the packing-noise floor";
  EXPECT_NEAR(e_best / 50e6, 1.0, 0.3) << "E = " << e_best;
  // mu is not identified by this target: an evaluation whose friction is at least 0.1 from
  // the true 0.44 fits the curve at least as well as the true parameters do (packing noise
  // outweighs friction's effect on the curve; docs/calibration.md).
  double mu_lo = 1, mu_hi = 0, mu_far = 0;
  for (const Evaluation& e : read_evaluations_csv(out / "evaluations.csv", spec))
    if (e.status == "ok" && e.objective <= f_true) {
      mu_lo = std::min(mu_lo, e.values[1]);
      mu_hi = std::max(mu_hi, e.values[1]);
      mu_far = std::max(mu_far, std::abs(e.values[1] - 0.44));
    }
  EXPECT_GE(mu_far, 0.1) << "mu in [" << mu_lo << ", " << mu_hi << "] fits as well as the "
                         << "truth (f_true = " << f_true << ")";
  std::cout << "identifiability: E = " << e_best * 1e-6 << " MPa (true 50), mu = " << mu_best
            << " (true 0.44), objective " << f_best << " vs " << f_true << " at the truth; mu in ["
            << mu_lo << ", " << mu_hi << "] fits as well as the truth\n";
  fs::remove_all(d);
}

}  // namespace
}  // namespace pipelines

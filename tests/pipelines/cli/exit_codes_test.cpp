// gangue's exit codes as a user meets them: 0 success, 1 a run that failed, 2 bad usage or bad
// input (README "Exit codes"); an unknown subcommand is named as such.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tests/pipelines/subprocess_util.hpp"

namespace {

namespace fs = std::filesystem;
using test_subprocess::slurp;
using test_subprocess::spawn;
using test_subprocess::wait_for;

struct Outcome {
  int code = -1;
  std::string output;
};

Outcome gangue(const std::vector<std::string>& args) {
  const fs::path log = fs::temp_directory_path() / ("gangue_exit_" + std::to_string(::getpid()));
  fs::remove(log);
  std::vector<std::string> a = {GANGUE_BIN};
  a.insert(a.end(), args.begin(), args.end());
  Outcome r;
  r.code = wait_for(spawn(a, log));
  r.output = slurp(log);
  fs::remove(log);
  return r;
}

TEST(ExitCodes, UnknownSubcommandIsNamedAndIsBadUsage) {
  const Outcome r = gangue({"frobnicate"});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("compress"), std::string::npos) << r.output;  // the known ones listed
}

TEST(ExitCodes, BadOptionsAndValuesAreTwo) {
  const fs::path out =
      fs::temp_directory_path() / ("gangue_exit_out_" + std::to_string(::getpid()));
  const std::string ci = std::string(GANGUE_SOURCE_DIR) + "/samples/compress/ci.toml";
  Outcome r = gangue({"compress", ci, "--threads", "-3", "--out", out.string()});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
  r = gangue({"compress", ci, "--no-such-option"});
  EXPECT_EQ(r.code, 2) << r.output;
  r = gangue({"clump", "--mesh", "/nonexistent/rock.ply", "--out", out.string()});
  EXPECT_EQ(r.code, 2) << r.output;
  // A value out of range in the config is bad input too, named by its key.
  r = gangue({"compress", ci, "--set", "grading.n=1.5", "--out", out.string(), "-q"});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("grading.n"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Every numeric option is range-checked at parse time: exit 2, the message names the option
// and the value (issue 17 item 5; an unsigned --seed used to take -3 as 2^64 - 3).
TEST(ExitCodes, NumericOptionsOutOfRangeAreTwoNamingOptionAndValue) {
  const fs::path out =
      fs::temp_directory_path() / ("gangue_exit_range_" + std::to_string(::getpid()));
  const std::string src = GANGUE_SOURCE_DIR;
  const std::string ci = src + "/samples/compress/ci.toml";
  const std::string cal = src + "/samples/calibrate/identify.toml";
  const std::vector<std::vector<std::string>> bad = {
      {"compress", ci, "--seed", "-3"},
      {"dem", src + "/samples/dem/drum_pour.toml", "--seed", "-3"},
      {"compress", ci, "--threads", "5000"},
      {"sweep", ci, "--jobs", "-2"},
      {"calibrate", cal, "--check", "--budget", "0"},
      {"calibrate", cal, "--check", "--batch", "-1"},
      {"calibrate", cal, "--check", "--jobs", "-7"},
      {"clump", "--class", "ellipsoid", "--dims", "20,14,8", "-n", "0"},
      {"clump", "--class", "prism", "--dims", "20,14,8", "--prism-sides", "2"},
      {"clump", "--class", "ellipsoid", "--dims", "20,14,8", "--resolution", "-1"},
  };
  for (std::vector<std::string> args : bad) {
    const std::string option = args[args.size() - 2], value = args.back();
    args.insert(args.end(), {"--out", out.string()});
    const Outcome r = gangue(args);
    EXPECT_EQ(r.code, 2) << args[0] << " " << option << " " << value << ": " << r.output;
    const std::string name = option == "-n" ? "--spheres" : option;
    EXPECT_NE(r.output.find(name), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(value), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << option;
  }
}

// A bad value given with --set is blamed on the override, not on the TOML file.
TEST(ExitCodes, SetErrorsNameTheOverride) {
  const fs::path out =
      fs::temp_directory_path() / ("gangue_exit_set_" + std::to_string(::getpid()));
  const std::string ci = std::string(GANGUE_SOURCE_DIR) + "/samples/compress/ci.toml";
  for (const char* ov : {"grading.n=1.5", "grading.nn=0.4", "compression.rate=\"3 kg\""}) {
    const Outcome r = gangue({"compress", ci, "--set", ov, "--out", out.string(), "-q"});
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--set '" + std::string(ov) + "'"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("ci.toml"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(ExitCodes, HelpAndVersionAreZero) {
  EXPECT_EQ(gangue({"--version"}).code, 0);
  EXPECT_EQ(gangue({"--help"}).code, 0);
  const Outcome r = gangue({"compress", "--help"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("compression.rate=\"0.05 m/s\""), std::string::npos) << r.output;
  // Each subcommand's --set help shows a key of its own configuration, not compress's.
  for (const auto& [cmd, key] :
       std::vector<std::pair<std::string, std::string>>{{"dem", "simulation.duration"},
                                                        {"shape", "segment.min_area_px"},
                                                        {"repose", "cylinder.lift_speed"},
                                                        {"clump", "--set"}}) {
    const Outcome h = gangue({cmd, "--help"});
    EXPECT_EQ(h.code, 0) << h.output;
    EXPECT_NE(h.output.find(key), std::string::npos) << cmd << ": " << h.output;
    EXPECT_EQ(h.output.find("compression.rate"), std::string::npos) << cmd << ": " << h.output;
  }
}

// gangue grade is a calculator: it prints the table twice in a row and writes nothing without
// --out (it used to refuse its second run because its default folder existed).
TEST(ExitCodes, GradePrintsWithoutWritingUnlessOut) {
  const fs::path cwd = fs::current_path();
  const fs::path dir = fs::temp_directory_path() / ("gangue_grade_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::current_path(dir);
  for (int k = 0; k < 2; ++k) {
    const Outcome r = gangue({"grade", "--n", "0.4", "--dmax", "40", "--sieves", "10,20,30,40"});
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("57.43"), std::string::npos) << r.output;  // the study's Table 1
  }
  EXPECT_TRUE(fs::is_empty(dir));
  const Outcome w = gangue({"grade", "--out", (dir / "g").string()});
  EXPECT_EQ(w.code, 0) << w.output;
  EXPECT_TRUE(fs::exists(dir / "g" / "grading.json"));
  fs::current_path(cwd);
  fs::remove_all(dir);
}

}  // namespace

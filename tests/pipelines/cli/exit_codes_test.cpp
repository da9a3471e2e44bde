// gangue's exit codes as a user meets them: 0 success, 1 a run that failed, 2 bad usage or bad
// input (README "Exit codes"); an unknown subcommand is named as such.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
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

TEST(ExitCodes, HelpAndVersionAreZero) {
  EXPECT_EQ(gangue({"--version"}).code, 0);
  EXPECT_EQ(gangue({"--help"}).code, 0);
  const Outcome r = gangue({"compress", "--help"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("compression.rate=\"0.05 m/s\""), std::string::npos) << r.output;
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

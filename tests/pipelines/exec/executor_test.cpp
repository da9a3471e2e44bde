// The executors: local (N at a time) and Slurm (a job array on the local one-node cluster of
// scripts/slurm/start.sh). Both must run every task, report each exit status and rerun only
// the tasks that failed.
#include "pipelines/exec/executor.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pipelines {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int count(const std::string& text, const std::string& word) {
  int n = 0;
  for (auto p = text.find(word); p != std::string::npos; p = text.find(word, p + 1)) ++n;
  return n;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("gangue_executor_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A task that fails (exit 3) the first time and succeeds after: it leaves a marker file.
Task fails_once(const fs::path& marker, const std::string& then) {
  return {{"/bin/sh", "-c",
           "if [ ! -e '" + marker.string() + "' ]; then touch '" + marker.string() +
               "'; exit 3; fi; " + then}};
}

TEST(Executor, ShellQuoteSurvivesQuotesAndSpaces) {
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(parse_executor_kind("slurm", "x"), ExecutorKind::kSlurm);
  EXPECT_THROW(parse_executor_kind("pbs", "--executor"), std::invalid_argument);
}

TEST(Executor, LocalRunsEveryTaskAndRerunsOnlyTheFailedOne) {
  const fs::path d = fresh_dir("local");
  std::vector<Task> tasks;
  for (int i = 0; i < 3; ++i)
    tasks.push_back(
        {{"/bin/sh", "-c", "echo ran >> '" + (d / ("ran_" + std::to_string(i))).string() + "'"}});
  tasks.push_back(fails_once(d / "marker", "echo ran >> '" + (d / "ran_3").string() + "'"));
  tasks.push_back({{"/bin/sh", "-c", "exit 7"}});
  ExecutorOptions o;
  o.jobs = 2;
  o.quiet = true;
  const std::vector<TaskResult> r = run_tasks(tasks, o, d / "work");
  ASSERT_EQ(r.size(), 5u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r[i].ok());
    EXPECT_EQ(r[i].attempts, 1);
    EXPECT_EQ(slurp(d / ("ran_" + std::to_string(i))), "ran\n") << "task " << i << " ran twice";
  }
  EXPECT_TRUE(r[3].ok());
  EXPECT_EQ(r[3].attempts, 2);
  EXPECT_EQ(slurp(d / "ran_3"), "ran\n");
  EXPECT_FALSE(r[4].ok());
  EXPECT_EQ(r[4].exit_code, 7);
  EXPECT_EQ(r[4].attempts, 2);
  EXPECT_EQ(count(slurp(d / "work/log/task_4.log"), "== attempt"), 2);
  fs::remove_all(d);
}

TEST(Executor, SlurmScriptNamesTheArrayAndTheClusterOptions) {
  ExecutorOptions o;
  o.kind = ExecutorKind::kSlurm;
  o.jobs = 2;
  o.partition = "compute";
  o.account = "proj42";
  o.time_limit = "00:30:00";
  const std::string s = slurm_array_script({0, 2, 5}, o, "/scratch/w", 2);
  EXPECT_NE(s.find("#SBATCH --array=0,2,5%2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --partition=compute\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --account=proj42\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --time=00:30:00\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --output=/scratch/w/log/task_%a.log\n"), std::string::npos);
  EXPECT_NE(s.find("'/scratch/w/rc'/task_$i.rc"), std::string::npos);
}

/// The local cluster of scripts/slurm/start.sh, found through SLURM_CONF (set by .ci/run) or
/// its default folder. In CI (CI=true) a missing cluster is a failure, elsewhere a skip.
bool need_slurm() {
  if (!std::getenv("SLURM_CONF") && fs::exists("/tmp/gangue-slurm/slurm.conf"))
    setenv("SLURM_CONF", "/tmp/gangue-slurm/slurm.conf", 1);
  if (slurm_available()) return true;
  const char* ci = std::getenv("CI");
  if (ci && std::string(ci) == "true")
    ADD_FAILURE() << "no Slurm cluster answers (CI=true): .ci/run starts one with "
                     "scripts/slurm/start.sh";
  return false;
}

TEST(SlurmExecutor, ThreeGangueRunsAsAJobArrayAndOnlyTheFailedTaskIsResubmitted) {
  if (!need_slurm()) {
    if (!HasFailure()) GTEST_SKIP() << "no Slurm cluster (bash scripts/slurm/start.sh)";
    return;
  }
  const fs::path d = fresh_dir("slurm");
  const std::string config = std::string(GANGUE_SOURCE_DIR) + "/samples/calibrate/tiny.toml";
  std::vector<Task> tasks;
  for (int i = 0; i < 3; ++i) {
    const std::string out = (d / ("run_" + std::to_string(i))).string();
    std::vector<std::string> argv{GANGUE_BIN,
                                  "compress",
                                  config,
                                  "--out",
                                  out,
                                  "--force",
                                  "-q",
                                  "--threads",
                                  "1",
                                  "--set",
                                  "sample.mass=\"0.03 kg\"",
                                  "--set",
                                  "grading.n=" + std::to_string(0.3 + 0.1 * i)};
    if (i == 1) {
      std::string cmd;
      for (const std::string& a : argv) cmd += shell_quote(a) + " ";
      tasks.push_back(fails_once(d / "marker", "exec " + cmd));
    } else {
      tasks.push_back({argv});
    }
  }
  ExecutorOptions o;
  o.kind = ExecutorKind::kSlurm;
  o.poll_seconds = 0.5;
  o.quiet = true;
  o.job_name = "gangue-test";
  const std::vector<TaskResult> r = run_tasks(tasks, o, d / "work");
  ASSERT_EQ(r.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r[i].ok()) << "task " << i << ": " << r[i].state << "\n"
                           << slurp(d / "work/log" / ("task_" + std::to_string(i) + ".log"));
    EXPECT_EQ(r[i].state, "COMPLETED");
    EXPECT_TRUE(fs::exists(d / ("run_" + std::to_string(i)) / "summary.json"));
    EXPECT_EQ(count(slurp(d / "work/log" / ("task_" + std::to_string(i) + ".log")), "== attempt"),
              i == 1 ? 2 : 1);
  }
  EXPECT_EQ(r[0].attempts, 1);
  EXPECT_EQ(r[1].attempts, 2);
  EXPECT_EQ(r[2].attempts, 1);
  EXPECT_NE(slurp(d / "work/array_2.sh").find("#SBATCH --array=1\n"), std::string::npos);
  fs::remove_all(d);
}

TEST(SlurmExecutor, SweepOfThreeGradingsRunsAsOneJobArray) {
  if (!need_slurm()) {
    if (!HasFailure()) GTEST_SKIP() << "no Slurm cluster (bash scripts/slurm/start.sh)";
    return;
  }
  const fs::path d = fresh_dir("sweep");
  const std::string config = std::string(GANGUE_SOURCE_DIR) + "/samples/calibrate/tiny.toml";
  std::vector<std::string> argv{GANGUE_BIN,
                                "sweep",
                                config,
                                "--n",
                                "0.3,0.4,0.5",
                                "--out",
                                (d / "out").string(),
                                "--threads",
                                "1",
                                "--executor",
                                "slurm",
                                "--set",
                                "sample.mass=\"0.03 kg\""};
  std::string cmd;
  for (const std::string& a : argv) cmd += shell_quote(a) + " ";
  cmd += "> " + shell_quote((d / "log.txt").string()) + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(d / "log.txt");
  const std::string script = slurp(d / "out/exec/array_1.sh");
  EXPECT_NE(script.find("#SBATCH --array=0,1,2\n"), std::string::npos) << script;
  EXPECT_FALSE(fs::exists(d / "out/exec/array_2.sh")) << "nothing failed, nothing resubmitted";
  const std::string csv = slurp(d / "out/sweep.csv");
  EXPECT_EQ(count(csv, "\n"), 4) << csv;  // header + n = 0.3, 0.4, 0.5
  for (const char* n : {"n0.3", "n0.4", "n0.5"})
    EXPECT_TRUE(fs::exists(d / "out" / n / "summary.json")) << n;
  fs::remove_all(d);
}

}  // namespace
}  // namespace pipelines

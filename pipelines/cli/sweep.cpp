// gangue sweep [CONFIG] --n 0.3,0.4,...: one compression test per n, then a comparison.
#include "pipelines/compress/sweep.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "pipelines/cli/commands.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/exec/executor.hpp"

namespace pipelines {
namespace {

struct SweepArgs {
  std::string config = "samples/compress/n04.toml";
  std::string n_list = "0.3,0.4,0.5,0.6,0.7";
  int jobs = 0;
  std::string executor = "local", partition, account, time_limit;
  CommonOptions common;
};

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    const std::string item = s.substr(start, comma == std::string::npos ? comma : comma - start);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0')
      throw std::invalid_argument("--n '" + s + "': '" + item + "' is not a number");
    if (!(x > 0 && x <= 1))
      throw std::invalid_argument("--n '" + s + "': n = " + item + " is outside (0, 1]");
    v.push_back(x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return v;
}

void run_sweep(const SweepArgs& a) {
  const std::vector<double> ns = parse_list(a.n_list);
  const ExecutorKind kind = parse_executor_kind(a.executor, "--executor");
  // Check the configuration for every n before anything runs or is written.
  for (double n : ns) {
    std::vector<std::string> set = a.common.set;
    set.push_back("grading.n=" + std::to_string(n));
    read_compress_spec(Config::load(a.config, set));
  }
  prepare_output_dir(a.common.out, a.common.force);
  const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  const int jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::min<long>(cores, ns.size()));
  const int threads =
      a.common.threads > 0 ? a.common.threads : std::max(1, static_cast<int>(cores / jobs));
  std::vector<std::filesystem::path> dirs;
  std::vector<Task> tasks;
  for (double n : ns) {
    char name[32];
    std::snprintf(name, sizeof name, "n%g", n);
    dirs.push_back(a.common.out / name);
    Task t;
    t.argv = {self_executable().string(),
              "compress",
              std::filesystem::absolute(a.config).string(),
              "--out",
              std::filesystem::absolute(dirs.back()).string(),
              "--force",
              "--seed",
              std::to_string(a.common.seed),
              "--threads",
              std::to_string(threads),
              "-q",
              "--set",
              "grading.n=" + std::to_string(n)};
    for (const std::string& s : a.common.set) t.argv.insert(t.argv.end(), {"--set", s});
    tasks.push_back(t);
  }
  ExecutorOptions xo;
  xo.kind = kind;
  xo.jobs = xo.kind == ExecutorKind::kLocal ? jobs : a.jobs;
  xo.cpus_per_task = threads;
  xo.partition = a.partition;
  xo.account = a.account;
  xo.time_limit = a.time_limit;
  xo.job_name = "gangue-sweep";
  // Locally a failed run fails again (same inputs); on a cluster it may have met a bad node.
  xo.max_attempts = xo.kind == ExecutorKind::kSlurm ? 2 : 1;
  std::cerr << "gangue sweep: " << ns.size() << " runs (" << a.executor << ", " << threads
            << " thread(s) each) -> " << a.common.out.string() << "\n";
  const std::vector<TaskResult> results = run_tasks(tasks, xo, a.common.out / "exec");
  int failures = 0;
  for (std::size_t k = 0; k < ns.size(); ++k) {
    std::cerr << "gangue sweep: n = " << ns[k] << (results[k].ok() ? " done" : " FAILED") << "\n";
    failures += !results[k].ok();
  }
  if (failures)
    throw std::runtime_error(std::to_string(failures) + " of the sweep's runs failed; see above");
  std::vector<SweepRow> rows;
  for (std::size_t k = 0; k < ns.size(); ++k) rows.push_back(read_sweep_row(dirs[k], ns[k]));
  write_sweep_results(rows, a.common.out, dirs);
  std::cout << sweep_csv(rows);
  const int best = stiffest_row(rows);
  if (best >= 0)
    std::cout << "stiffest: n = " << rows[best].n
              << " (smallest strain at the highest common stress); "
              << "the lab found n = 0.4 stiffest\n";
  std::cout << "results in " << a.common.out.string() << "\n";
}

}  // namespace

void register_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "the compression test for several grading exponents n");
  cmd->add_option("config", args->config, "test configuration (TOML, docs/compress.md)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--n", args->n_list, "grading exponents, comma separated")->capture_default_str();
  cmd->add_option("--jobs", args->jobs,
                  "local: runs at a time (0 = one per core); slurm: array throttle (0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--executor", args->executor, "local or slurm (a job array; docs/calibration.md)")
      ->capture_default_str();
  cmd->add_option("--partition", args->partition, "slurm: sbatch --partition");
  cmd->add_option("--account", args->account, "slurm: sbatch --account");
  cmd->add_option("--time", args->time_limit, "slurm: sbatch --time per run (HH:MM:SS)");
  add_common_options(*cmd, args->common, "out/sweep", R"(compression.rate="0.05 m/s")");
  cmd->callback([args] { run_sweep(*args); });
}

}  // namespace pipelines

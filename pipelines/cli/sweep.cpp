// gangue sweep [CONFIG] --n 0.3,0.4,...: one compression test per n, then a comparison.
#include "pipelines/compress/sweep.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "pipelines/cli/commands.hpp"
#include "pipelines/cli/subprocess.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/compress/compress_spec.hpp"

namespace pipelines {
namespace {

struct SweepArgs {
  std::string config = "samples/compress/n04.toml";
  std::string n_list = "0.3,0.4,0.5,0.6,0.7";
  int jobs = 0;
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
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int failures = 0;
  auto start = [&](std::size_t k) {
    char name[32];
    std::snprintf(name, sizeof name, "n%g", ns[k]);
    const std::filesystem::path dir = a.common.out / name;
    std::vector<std::string> args{"compress",
                                  a.config,
                                  "--out",
                                  dir.string(),
                                  "--force",
                                  "--seed",
                                  std::to_string(a.common.seed),
                                  "--threads",
                                  std::to_string(threads),
                                  "-q",
                                  "--set",
                                  "grading.n=" + std::to_string(ns[k])};
    for (const std::string& s : a.common.set) args.insert(args.end(), {"--set", s});
    running[spawn_self(args)] = k;
    std::cerr << "gangue sweep: started n = " << ns[k] << " (" << jobs << " at a time, " << threads
              << " threads each) -> " << dir.string() << "\n";
  };
  for (double n : ns) {
    char name[32];
    std::snprintf(name, sizeof name, "n%g", n);
    dirs.push_back(a.common.out / name);
  }
  while (next < ns.size() || !running.empty()) {
    while (next < ns.size() && static_cast<int>(running.size()) < jobs) start(next++);
    const auto [pid, code] = wait_any_child();
    if (pid < 0) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const bool ok = code == 0;
    std::cerr << "gangue sweep: n = " << ns[it->second] << (ok ? " done" : " FAILED") << "\n";
    if (!ok) ++failures;
    running.erase(it);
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
  cmd->add_option("--jobs", args->jobs, "runs at a time (0 = one per core)")->capture_default_str();
  add_common_options(*cmd, args->common, "out/sweep");
  cmd->callback([args] { run_sweep(*args); });
}

}  // namespace pipelines

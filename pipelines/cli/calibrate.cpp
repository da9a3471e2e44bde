// gangue calibrate CALIBRATION.toml: contact parameters by inversion of target curves.
#include <iostream>
#include <memory>

#include "pipelines/calibrate/calibration.hpp"
#include "pipelines/cli/commands.hpp"
#include "pipelines/common/config.hpp"

namespace pipelines {
namespace {

struct CalibrateArgs {
  std::string file;
  std::filesystem::path out = "out/calibrate";
  bool force = false, quiet = false, check = false;
  std::vector<std::string> set;
  std::string executor, partition, account, time_limit;
  int jobs = -1, budget = 0, batch = 0;
};

void run_calibrate(const CalibrateArgs& a) {
  const Config cfg = Config::load(a.file, a.set);
  CalibrationSpec spec = read_calibration_spec(cfg);
  if (!a.executor.empty()) spec.executor.kind = parse_executor_kind(a.executor, "--executor");
  if (a.jobs >= 0) spec.executor.jobs = a.jobs;
  if (!a.partition.empty()) spec.executor.partition = a.partition;
  if (!a.account.empty()) spec.executor.account = a.account;
  if (!a.time_limit.empty()) spec.executor.time_limit = a.time_limit;
  if (a.budget > 0) spec.budget = a.budget;
  if (a.batch > 0) spec.batch = a.batch;
  if (a.check) {
    std::cout << a.file << ": " << spec.parameters.size() << " parameter(s), "
              << spec.targets.size() << " curve target(s)";
    if (!spec.repose_targets.empty())
      std::cout << " and " << spec.repose_targets.size() << " angle-of-repose target(s)";
    std::cout << ", budget " << spec.budget << " x " << spec.seeds.size() << " run(s) of "
              << spec.config.string() << ": valid\n";
    return;
  }
  const CalibrationResult r = calibrate(spec, a.out, self_executable(), a.force, a.quiet);
  const Evaluation& best = r.evaluations[static_cast<std::size_t>(r.best)];
  std::cout << "calibration: " << r.evaluations.size() << " evaluations (" << r.new_runs
            << " run now), best " << best.run_dir << ", objective " << best.objective << "\n";
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    std::cout << "  " << spec.parameters[k].key << " = " << best.values[k] << "\n";
  for (std::size_t t = 0; t < spec.targets.size(); ++t)
    std::cout << "  target '" << spec.targets[t].name << "': relative strain error "
              << best.errors[t] << "\n";
  for (std::size_t t = 0; t < spec.repose_targets.size(); ++t)
    std::cout << "  target '" << spec.repose_targets[t].name << "': relative angle error "
              << best.errors[spec.targets.size() + t] << " (target "
              << spec.repose_targets[t].angle * 180.0 / 3.14159265358979323846 << " deg)\n";
  std::cout << "best configuration: " << (a.out / "best.toml").string() << "\nresults in "
            << a.out.string() << "\n";
}

}  // namespace

void register_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "contact parameters by inversion of target curves (docs/calibration.md)");
  cmd->add_option("calibration", args->file, "calibration file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", args->out, "results folder (an existing one is resumed)")
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "start anew in a folder that holds another calibration");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->add_flag("--check", args->check, "check the calibration file and its bounds, run nothing");
  cmd->add_option("--set", args->set, "override a key of the calibration file")->take_all();
  cmd->add_option("--budget", args->budget, "evaluations in all (overrides calibration.budget)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--batch", args->batch, "evaluations at a time (overrides calibration.batch)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--executor", args->executor, "local or slurm (overrides executor.kind)");
  cmd->add_option("--jobs", args->jobs, "local: runs at a time; slurm: array throttle (0 = all)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--partition", args->partition, "slurm: sbatch --partition");
  cmd->add_option("--account", args->account, "slurm: sbatch --account");
  cmd->add_option("--time", args->time_limit, "slurm: sbatch --time per evaluation (HH:MM:SS)");
  cmd->callback([args] { run_calibrate(*args); });
}

}  // namespace pipelines

// gangue repose CONFIG: the angle of repose of the compress sample, by a lifted cylinder.
#include "pipelines/repose/repose.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include "pipelines/cli/commands.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/repose/repose_report.hpp"
#include "pipelines/repose/repose_spec.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

struct ReposeArgs {
  std::string config;
  CommonOptions common;
  bool quiet = false;
};

void run_repose_command(const ReposeArgs& a) {
  apply_threads(a.common.threads);
  // Read and check everything before anything is written.
  const Config cfg = Config::load(a.config, a.common.set);
  const ReposeSpec spec = read_repose_spec(cfg);
  const bool fresh_dir = !fs::exists(a.common.out);
  prepare_output_dir(a.common.out, a.common.force);
  write_file_atomic(a.common.out / "config.resolved.toml", cfg.resolved_toml());
  const bool quiet = a.quiet;
  ReposeRun run;
  try {
    run = run_repose(spec, a.common.seed, [quiet](const std::string& s) {
      if (!quiet) std::cerr << "gangue repose: " << s << "\n";
    });
  } catch (const dem::SimulationError& e) {
    throw std::runtime_error(a.config + ": the simulation failed: " + e.what());
  } catch (const std::runtime_error& e) {
    // Placement impossible or never at rest: nothing of this run stays in the folder.
    std::error_code ec;
    fs::remove(a.common.out / "config.resolved.toml", ec);
    if (fresh_dir) fs::remove(a.common.out, ec);  // only if empty
    throw std::runtime_error(a.config + ": " + e.what());
  }
  const std::string text = write_repose_results(spec, run, a.config, a.common.out);
  if (!a.quiet) std::cout << text;
}

}  // namespace

void register_repose_command(CLI::App& app) {
  auto args = std::make_shared<ReposeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "repose", "angle of repose of the graded gangue sample: a cylinder lifted from a heap");
  cmd->add_option("config", args->config, "test configuration (TOML, docs/repose.md)")
      ->required()
      ->check(CLI::ExistingFile);
  add_common_options(*cmd, args->common, "out/repose", R"(cylinder.lift_speed="0.05 m/s")");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->callback([args] { run_repose_command(*args); });
}

}  // namespace pipelines

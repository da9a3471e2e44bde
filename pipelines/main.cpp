// gangue: granular mechanics of mine backfill, from particle photographs to compression tests.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "pipelines/commands.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pipelines {

void add_common_options(CLI::App& cmd, CommonOptions& o, const std::string& default_out) {
  o.out = default_out;
  cmd.add_option("-o,--out", o.out, "results folder")->capture_default_str();
  cmd.add_flag("--force", o.force, "replace the files of an existing results folder");
  cmd.add_option("--seed", o.seed, "random seed")->capture_default_str();
  cmd.add_option("--set", o.set, "override a config key: --set walls.platen.velocity=0.05")
      ->take_all();
  cmd.add_option("--threads", o.threads, "OpenMP threads (0 = all cores)")->capture_default_str();
}

void apply_threads(int threads) {
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#else
  (void)threads;
#endif
}

}  // namespace pipelines

int main(int argc, char** argv) {
  CLI::App app{"gangue: granular mechanics of mine backfill (shape -> clump -> DEM -> tests)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gangue 0.1.0");
  pipelines::register_dem_command(app);
  pipelines::register_run_command(app);
  pipelines::register_shape_command(app);
  pipelines::register_clump_command(app);
  pipelines::register_grade_command(app);
  pipelines::register_compress_command(app);
  pipelines::register_sweep_command(app);
  pipelines::register_calibrate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const pipelines::CommandExit& e) {
    std::cerr << "gangue: " << e.what() << "\n";
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "gangue: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

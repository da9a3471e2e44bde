// gangue: granular mechanics of mine backfill, from particle photographs to compression tests.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "pipelines/cli/commands.hpp"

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

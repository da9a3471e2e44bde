// gangue: granular mechanics of mine backfill, from particle photographs to compression tests.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "pipelines/cli/commands.hpp"
#include "pipelines/cli/examples.hpp"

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
  pipelines::register_repose_command(app);
  pipelines::register_sweep_command(app);
  pipelines::register_calibrate_command(app);
  app.footer(pipelines::help_examples(""));
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    sub->footer(pipelines::help_examples(sub->get_name()));
  // Exit codes (README "Exit codes"): 0 success; 1 the run failed (I/O, numerics, a run that
  // cannot finish); 2 bad usage or bad input (unknown subcommand or option, a value out of
  // range, a bad file or config value); 130 / 143 stopped by SIGINT / SIGTERM with a checkpoint.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string name = argv[1];
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == name;
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "gangue: unknown subcommand '" << name << "' (one of: " << names
                << "; gangue --help lists them)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the message (or the help) as CLI11 does
    return code == 0 ? 0 : 2;
  } catch (const pipelines::CommandExit& e) {
    std::cerr << "gangue: " << e.what() << "\n";
    return e.code;
  } catch (const std::invalid_argument& e) {  // bad input: a file, a config key, a value
    std::cerr << "gangue: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gangue: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

#pragma once
/// \file Subcommands of the `gangue` executable. Each lives in pipelines/cli/<name>.cpp and
/// registers itself on the CLI11 app; main.cpp only lists them.

#include <CLI/CLI.hpp>

#include "pipelines/cli/common_options.hpp"

namespace pipelines {

/// `gangue dem`: one DEM scenario from a TOML file (pipelines/cli/dem.cpp).
void register_dem_command(CLI::App& app);
/// `gangue run`: the whole chain with a manifest of stage hashes (pipelines/cli/run.cpp).
void register_run_command(CLI::App& app);
/// `gangue shape`: photographs -> shape library (pipelines/cli/shape.cpp).
void register_shape_command(CLI::App& app);
/// `gangue clump`: surfaces -> clump templates (pipelines/cli/clump.cpp).
void register_clump_command(CLI::App& app);
/// `gangue grade`: a grading curve -> particle counts (pipelines/cli/grade.cpp).
void register_grade_command(CLI::App& app);
/// `gangue compress`: one confined compression test (pipelines/cli/compress.cpp).
void register_compress_command(CLI::App& app);
/// `gangue repose`: the angle of repose by a lifted cylinder (pipelines/cli/repose.cpp).
void register_repose_command(CLI::App& app);
/// `gangue sweep`: compression tests over grading exponents (pipelines/cli/sweep.cpp).
void register_sweep_command(CLI::App& app);
/// `gangue calibrate`: parameters by inversion of target curves (pipelines/cli/calibrate.cpp).
void register_calibrate_command(CLI::App& app);

}  // namespace pipelines

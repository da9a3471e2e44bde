#pragma once
/// \file The outputs of `gangue repose` (docs/repose.md, "Output files"): summary.json,
/// profile.csv, heap_profile.png (+ .svg) and the final state as VTK (particles.vtp).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pipelines/repose/repose.hpp"

namespace pipelines {

/// The summary of a run as JSON (angle_deg {mean, std, per_sector}, heap, sample, times).
nlohmann::json repose_summary(const ReposeSpec& spec, const ReposeRun& run,
                              const std::string& config_name);

/// Writes every output file into `out` (which exists) and returns the terminal report.
/// \throws std::runtime_error (a file cannot be written).
std::string write_repose_results(const ReposeSpec& spec, const ReposeRun& run,
                                 const std::string& config_name, const std::filesystem::path& out);

}  // namespace pipelines

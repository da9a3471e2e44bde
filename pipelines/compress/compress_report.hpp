#pragma once
/// \file Writes the results of a compression run: stress_strain.csv, summary.json (the typed
/// CompressSummary, with the Table 4-like table), plots and the VTK time series; returns the
/// terminal report.

#include <filesystem>
#include <string>

#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/compress_summary.hpp"
#include "pipelines/compress/run_records.hpp"

namespace pipelines {

struct CompressReport {
  std::string text;  ///< the closing report for the terminal
  MacroAnalysis macro;
  std::vector<MicroState> micro;  ///< at the analysis states, by strain
  CompressSummary summary;        ///< as written to summary.json
};

/// stress_strain.csv: one row per curve point (stress in MPa, the tangent modulus of `macro`).
/// \throws std::runtime_error on I/O failure.
void write_stress_strain_csv(const std::filesystem::path& file, const CompressionRun& run,
                             const MacroAnalysis& macro);

/// trajectories.csv: one row per sample of a tracked particle's path (run.trajectory, by step
/// then particle): particle_id, step, time_s, strain, x_m, y_m, z_m, omega_{x,y,z}_rad_s,
/// max_speed_m_s. \throws std::runtime_error on I/O failure.
void write_trajectories_csv(const std::filesystem::path& file, const CompressionRun& run);

/// Analyses `run` and writes every result file into `out` (which must exist), each through
/// AtomicFile. \throws std::runtime_error on I/O failure.
CompressReport write_compress_results(const CompressSpec& spec, const CompressionRun& run,
                                      const std::string& config_name,
                                      const std::filesystem::path& out);

}  // namespace pipelines

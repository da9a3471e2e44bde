#pragma once
/// \file Writes the results of a compression run: stress_strain.csv, summary.json (with the
/// Table 4-like table), plots and the VTK time series; returns the terminal report.

#include <filesystem>
#include <string>

#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/compression.hpp"

namespace pipelines {

struct CompressReport {
  std::string text;  ///< the closing report for the terminal
  MacroAnalysis macro;
  std::vector<MicroState> micro;  ///< at the analysis states, by strain
};

/// Analyses `run` and writes every result file into `out` (which must exist), each through
/// AtomicFile. \throws std::runtime_error on I/O failure.
CompressReport write_compress_results(const CompressSpec& spec, const CompressionRun& run,
                                      const std::string& config_name,
                                      const std::filesystem::path& out);

}  // namespace pipelines

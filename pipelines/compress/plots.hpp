#pragma once
/// \file PNG plots drawn with OpenCV's drawing functions (cv::line, cv::putText) and encoded
/// by cv::imencode: the stress-strain curve with its typical points, vertical sections of
/// the force-chain network and particle trajectories / angular velocities; a generic line
/// chart for the sweep. OpenCV stays inside plots.cpp.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/run_records.hpp"

namespace pipelines {

/// Writes stress_strain.png, force_chains_<state>.png (one per analysis state) and
/// trajectories.png into `out`; returns the file names. `slab`: thickness [m] of the
/// vertical section y in [-slab/2, slab/2] that is drawn.
std::vector<std::string> write_compression_plots(const CompressionRun& run,
                                                 const MacroAnalysis& macro,
                                                 const std::vector<std::size_t>& state_index,
                                                 const std::vector<std::string>& state_name,
                                                 double strong_fraction, double slab,
                                                 const std::filesystem::path& out);

/// One series of a line chart.
struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  std::array<int, 3> rgb{0, 0, 0};
  bool markers = false;
};

/// A line chart (axes, ticks, labels, legend) written as PNG to `file`.
/// \throws std::runtime_error if encoding or writing fails.
void write_line_plot(const std::filesystem::path& file, const std::string& title,
                     const std::string& x_label, const std::string& y_label,
                     const std::vector<PlotSeries>& series);

}  // namespace pipelines

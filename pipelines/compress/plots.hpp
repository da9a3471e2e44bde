#pragma once
/// \file Plots drawn with PLplot (C++ API, cairo drivers): each PNG has a vector SVG of the same
/// figure beside it (same stem). The stress-strain curve with its typical points and, when an
/// experimental curve is given, the measured points; vertical sections of the force-chain
/// network; particle trajectories and angular speeds; a generic line chart for the sweep.
/// Every panel has axis ticks and units; sections and trajectories have a scale bar. PLplot
/// stays inside plots.cpp.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/run_records.hpp"

namespace pipelines {

/// What the curve plot says besides the curve: which sample and platen, and reference points
/// (e.g. the source study's) drawn on it.
struct CurveNotes {
  std::string caption;                               ///< "ci.toml, full platen 60 mm"
  std::vector<std::pair<double, double>> reference;  ///< (strain [-], stress [Pa])
  std::string reference_name;                        ///< legend of the reference points
};

/// Writes stress_strain.png, force_chains_<state>.png (one per analysis state) and
/// trajectories.png, each with its .svg, into `out`; returns the PNG names. `slab`: thickness [m]
/// of the vertical section y in [-slab/2, slab/2] that is drawn.
std::vector<std::string> write_compression_plots(const CompressionRun& run,
                                                 const MacroAnalysis& macro,
                                                 const std::vector<std::size_t>& state_index,
                                                 const std::vector<std::string>& state_name,
                                                 double strong_fraction, double slab,
                                                 const std::filesystem::path& out,
                                                 const CurveNotes& notes = {});

/// One series of a line chart.
struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  std::array<int, 3> rgb{0, 0, 0};
  bool markers = false;
};

/// A line chart (axes, ticks, labels, legend) written as PNG to `file` and as SVG beside it.
/// \throws std::runtime_error naming the file if PLplot writes nothing.
void write_line_plot(const std::filesystem::path& file, const std::string& title,
                     const std::string& x_label, const std::string& y_label,
                     const std::vector<PlotSeries>& series);

}  // namespace pipelines

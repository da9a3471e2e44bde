#pragma once
/// \file `gangue sweep`: one compression test per grading exponent n, run as child processes
/// of this executable (several at once when cores allow), joined into one comparison table
/// and plots.

#include <filesystem>
#include <string>
#include <vector>

namespace pipelines {

/// One row of the comparison (from a run's summary.json).
struct SweepRow {
  double n = 0;
  double porosity = 0, dry_density = 0;             ///< bed after deposition [-], [kg/m^3]
  double strain_1 = 0, strain_2 = 0, strain_4 = 0;  ///< strain at 1, 2, 4 MPa (NaN if not reached)
  std::vector<double> moduli;                       ///< E_s per interval [Pa] (NaN if not reached)
  std::vector<std::string> intervals;               ///< "0-1 MPa", ...
  double final_stress = 0, final_strain = 0;
  bool target_reached = false;
};

/// Reads the row of one run folder (summary.json). \throws std::runtime_error naming the file.
SweepRow read_sweep_row(const std::filesystem::path& run_dir, double n);

/// Comparison table as CSV text.
std::string sweep_csv(const std::vector<SweepRow>& rows);
/// Index of the stiffest grading: the smallest strain at 4 MPa (or at 2, 1 MPa if 4 was never
/// reached by all); -1 if none comparable.
int stiffest_row(const std::vector<SweepRow>& rows);

/// Writes sweep.csv, sweep.json, sweep_curves.png (all stress-strain curves) and
/// sweep_moduli.png into `out` from the run folders out/n<value>.
void write_sweep_results(const std::vector<SweepRow>& rows, const std::filesystem::path& out,
                         const std::vector<std::filesystem::path>& run_dirs);

}  // namespace pipelines

#pragma once
/// \file `gangue calibrate`: contact parameters by inversion. Any keys of a compression-test
/// configuration (bounds, linear or log scale) are searched by dlib's global_function_search
/// (the MaxLIPO + trust-region method behind find_min_global) so that the simulated
/// stress-strain curve matches target curves and the simulated angle of repose matches target
/// angles; every evaluation is one `gangue compress` run per seed (and one `gangue repose` run
/// per seed and angle target), run through an executor (locally N at a time, or a Slurm job array),
/// kept in evaluations.csv and never rerun. docs/calibration.md.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pipelines/exec/executor.hpp"

namespace pipelines {

class Config;

enum class ParameterScale { kLinear, kLog };

/// One searched configuration key, in SI.
struct CalibrationParameter {
  std::string key;          ///< dotted config key, e.g. "materials.gangue.youngs_modulus"
  double min = 0, max = 0;  ///< bounds [SI unit of the key], min < max (> 0 for log)
  ParameterScale scale = ParameterScale::kLinear;
};

/// A target stress-strain curve: strains the test must show at given stresses.
struct CurveTarget {
  std::string name;
  std::vector<std::pair<double, double>> points;  ///< (stress [Pa] > 0, strain [-] > 0)
  double weight = 1.0;                            ///< > 0
};

/// A target angle of repose: the mean angle of `gangue repose` on its own configuration, with
/// the same searched parameters (their keys must exist there too).
struct ReposeTarget {
  std::string name;
  double angle = 0;              ///< target mean angle [rad], in (0, pi/2)
  double weight = 1.0;           ///< > 0
  std::filesystem::path config;  ///< the `gangue repose` configuration
  std::vector<std::string> set;  ///< its fixed `--set` overrides
};

/// The calibration file, resolved (paths absolute or relative to the working directory).
struct CalibrationSpec {
  std::filesystem::path config;  ///< the compression test configuration being calibrated
  std::vector<std::string> set;  ///< fixed `--set` overrides of that configuration
  std::vector<CalibrationParameter> parameters;
  std::vector<CurveTarget> targets;
  std::vector<ReposeTarget> repose_targets;  ///< after the curves in every list of errors
  int budget = 20;                           ///< evaluations in all (including resumed ones), >= 1
  int batch = 1;                             ///< evaluations asked of the optimizer at a time, >= 1
  /// Seeds of the runs of every evaluation (common random numbers: the same placements for
  /// every parameter set). Several seeds make each evaluation that many replicate runs, whose
  /// strains are averaged at each target stress, so the packing's noise is averaged out.
  std::vector<std::uint64_t> seeds{20240611};
  /// One deposited bed per seed for every evaluation (`calibration.shared_bed`): the bed is
  /// deposited once with the test configuration and the fixed overrides (beds/seed_<s>/, by
  /// `gangue compress --deposit-only`), and each evaluation loads it with its parameters
  /// (`--from-bed`, re-settled under them first). The searched parameters then act in the
  /// loading only, the deposition is paid once, and every evaluation starts from the same
  /// packing. Parameters of the sample itself (sample., grading., shapes., drum.) are refused.
  bool shared_bed = false;
  std::uint64_t optimizer_seed = 1;  ///< seed of the optimizer's random choices
  double relative_noise = 0.001;     ///< dlib's relative_noise_magnitude of the objective
  int threads = 1;                   ///< OpenMP threads per evaluation
  ExecutorOptions executor;          ///< [executor] table
};

/// Reads a calibration file. \throws ConfigError naming the file, key and value (unknown key,
/// missing parameter or target, bounds in the wrong order, a key absent from the test config,
/// a bound the test refuses, a target stress above the test's compression.target_stress).
CalibrationSpec read_calibration_spec(const Config& cfg);

/// Relative RMS strain error of a simulated curve against a target:
/// sqrt(mean_i ((eps_sim(sigma_i) - eps_i) / eps_i)^2), eps_sim(sigma) the first crossing of
/// sigma (linear interpolation). A stress the run never reached is given the strain of the
/// last row scaled by sigma_i / sigma_last (a secant extrapolation, at least the last strain),
/// so a too-stiff and a too-soft run are both penalised and the objective stays continuous.
/// `sim`: (stress [Pa], strain) rows in loading order. \throws std::invalid_argument if empty.
double curve_error(const std::vector<std::pair<double, double>>& sim, const CurveTarget& target);
/// The same for replicate runs: their strains are averaged at each target stress first.
double curve_error(const std::vector<std::vector<std::pair<double, double>>>& sims,
                   const CurveTarget& target);

/// Strain of a simulated curve at `stress` [Pa] as curve_error uses it (first crossing, or
/// the secant extrapolation past the last row).
double strain_at_stress_or_secant(const std::vector<std::pair<double, double>>& sim, double stress);

/// Mean over replicate curves of strain_at_stress_or_secant.
double mean_strain_at(const std::vector<std::vector<std::pair<double, double>>>& sims,
                      double stress);

/// Weighted mean of the squared target errors: sum w_t e_t^2 / sum w_t.
double calibration_objective(const std::vector<double>& errors,
                             const std::vector<CurveTarget>& targets);
/// The same over the curve targets, then the angle targets (errors in that order).
double calibration_objective(const std::vector<double>& errors,
                             const std::vector<CurveTarget>& targets,
                             const std::vector<ReposeTarget>& repose_targets);

/// Relative error of the mean simulated angle over replicate runs against a target:
/// (mean_k angle_k - target) / target. \throws std::invalid_argument if `angles` is empty.
double angle_error(const std::vector<double>& angles, const ReposeTarget& target);

/// One evaluation (a row of evaluations.csv).
struct Evaluation {
  int index = 0;               ///< 1, 2, ... (run folder eval_<index>)
  std::vector<double> values;  ///< one per parameter [SI]
  double objective = 0;        ///< as told to the optimizer (failed runs: a penalty)
  std::vector<double> errors;  ///< one per curve target, then per angle target (NaN: failed)
  std::string status;          ///< "ok" or "failed"
  double wall_s = 0;  ///< wall time of its runs (deposition + loading, summed over seeds) [s]
  std::string
      run_dir;  ///< relative to the calibration's folder (seed_<s>/ inside for several seeds)
};

/// Reads evaluations.csv back; its header must name the same parameters and targets.
/// \throws std::invalid_argument naming the file and line.
std::vector<Evaluation> read_evaluations_csv(const std::filesystem::path& file,
                                             const CalibrationSpec& spec);
/// Text of evaluations.csv (header and every row, full precision).
std::string evaluations_csv(const std::vector<Evaluation>& evals, const CalibrationSpec& spec);

/// Result of a calibration.
struct CalibrationResult {
  std::vector<Evaluation> evaluations;  ///< all, in index order
  int best = -1;                        ///< position of the best evaluation in `evaluations`
  int new_runs = 0;                     ///< runs started by this call (0 when all were done)
};

/// Runs (or resumes) the calibration into `out`: evaluations.csv, eval_<i>/ run folders,
/// exec/ (executor logs), best.toml (the test configuration with the best parameters),
/// calibration.json, convergence.png, best_curve.png and identity.txt (what makes two
/// calibrations the same: the resolved test configuration, parameters, targets, seeds).
/// `gangue` is the executable that runs an evaluation (`gangue compress`, `gangue repose`). An
/// existing `out` with the same identity is resumed: finished evaluations are read back, never
/// rerun, and only the rest of the budget runs (a larger budget continues a finished calibration).
/// A different identity is refused unless `force` (then evaluations.csv starts anew). \throws
/// std::runtime_error when no evaluation succeeded.
CalibrationResult calibrate(const CalibrationSpec& spec, const std::filesystem::path& out,
                            const std::filesystem::path& gangue, bool force, bool quiet);

}  // namespace pipelines

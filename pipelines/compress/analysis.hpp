#pragma once
/// \file Macro and micro analysis of a compression run: moduli, typical points, comparison
/// with a measured curve; force chains, coordination, porosity by height, particle motion.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipelines/compress/run_records.hpp"

namespace pipelines {

// --- macro --------------------------------------------------------------------------------

/// Strain at which the curve first reaches `stress` [Pa] (linear interpolation between
/// rows); NaN if never reached.
double strain_at_stress(const std::vector<CurvePoint>& curve, double stress);

/// Tangent modulus dσ/dε at each row [Pa]: least-squares slope over the rows within
/// +-half_window of strain around it.
std::vector<double> tangent_modulus(const std::vector<CurvePoint>& curve, double half_window);

/// Indices (into x) of the `breaks` breakpoints of the least-squares piecewise-linear fit of
/// y(x) with breaks + 1 segments (each >= 3 points), by dynamic programming over at most
/// 200 evenly spaced rows. Empty if there are too few points.
std::vector<std::size_t> piecewise_breakpoints(const std::vector<double>& x,
                                               const std::vector<double>& y, int breaks);

/// E_s = Δσ/Δε over [lower, upper] stress.
struct ModulusInterval {
  double stress_lo = 0, stress_hi = 0;  ///< [Pa]
  double strain_lo = 0, strain_hi = 0;  ///< [-] (NaN if not reached)
  double modulus = 0;                   ///< [Pa] (NaN if not reached)
};

struct TypicalPoint {
  std::string name;  ///< "A", "B", ...
  double strain = 0, stress = 0;
  std::size_t row = 0;  ///< index into the curve
};

/// Measured curve vs ours: E_R = |ε_p - ε_n| / ε_p at each measured stress.
struct ExperimentComparison {
  std::vector<double> stress, strain_measured, strain_simulated, relative_error;
  double max_error = 0, mean_error = 0;
};

/// Reads a measured curve: CSV with a header naming a stress column (`stress_MPa` or
/// `stress_Pa`) and a `strain` column. \throws std::runtime_error / std::invalid_argument
/// naming the file and line.
std::vector<std::pair<double, double>> read_experimental_csv(const std::filesystem::path& f);

/// Compares at each measured (stress [Pa], strain) point with a strain > 0.
ExperimentComparison compare_with_experiment(const std::vector<CurvePoint>& curve,
                                             const std::vector<std::pair<double, double>>& exp);

/// A fall of the platen stress while the platen keeps moving down: from a peak to the lowest
/// stress before the curve climbs above that peak again (or ends). What else the rows say at
/// the two ends tells a collapse of the bed's skeleton (the floor stress falls with it, elastic
/// energy turns into kinetic) from a lost platen contact alone (the floor stays loaded).
struct StressDrop {
  std::size_t row_peak = 0, row_low = 0;               ///< curve rows
  double strain_peak = 0, strain_low = 0;              ///< [-]
  double stress_peak = 0, stress_low = 0;              ///< platen stress [Pa]
  double floor_stress_peak = 0, floor_stress_low = 0;  ///< floor stress at the same rows [Pa]
  double elastic_peak = 0, elastic_low = 0;            ///< contact elastic energy [J]
  double kinetic_peak = 0;                             ///< kinetic energy at the peak row [J]
  double kinetic_max = 0;  ///< largest kinetic energy from the peak to the low row [J]
};

/// What a drop says: "skeleton" when the floor stress fell by at least half the platen
/// stress's fraction (the load path through the bed gave way), else "platen" (the platen lost
/// its grains while the bed stayed loaded).
std::string stress_drop_reading(const StressDrop& d);

/// The drops of the curve deeper than `min_fraction` of their peak stress, for peaks of at
/// least `min_stress` [Pa], in order of strain.
std::vector<StressDrop> find_stress_drops(const std::vector<CurvePoint>& curve, double min_fraction,
                                          double min_stress);

/// The drops the report lists: deeper than 10 % of their peak, for peaks of at least 10 x the
/// first row's stress (the seating stress), so that seating's wobbles are left out.
std::vector<StressDrop> reported_stress_drops(const std::vector<CurvePoint>& curve);

struct MacroAnalysis {
  std::vector<ModulusInterval> moduli;
  std::vector<double> tangent;  ///< per curve row [Pa]
  std::vector<TypicalPoint> typical;
  std::optional<ExperimentComparison> experiment;
  std::vector<StressDrop> drops;  ///< reported_stress_drops(curve)
};

/// Moduli over [0, b1], [b1, b2], ..., [b_last, final stress] and the typical points.
MacroAnalysis analyse_macro(const std::vector<CurvePoint>& curve,
                            const std::vector<double>& moduli_breaks, int typical_points);

// --- micro --------------------------------------------------------------------------------

/// Force-chain and structure statistics of one state.
struct MicroState {
  std::string label;
  double strain = 0, stress = 0, height = 0;  ///< [-], [Pa], platen height [m]
  /// Particle-particle contacts carrying a compressive force, counted sphere-sphere (as EDEM
  /// counts contacts: two clumps touching with two sphere pairs are two contacts).
  long chains = 0;
  long pairs = 0;             ///< distinct particle pairs among them
  long strong = 0, weak = 0;  ///< force > / <= strong_fraction x max_force (the study's rule)
  /// The mean-force split of Radjai et al. (1998, PRL 80, 61): strong above the mean
  /// particle-particle force, weak at or below it.
  long strong_mean = 0, weak_mean = 0;
  double max_force = 0;                 ///< largest particle-particle contact force [N]
  double max_wall_force = 0;            ///< largest particle-wall contact force [N]
  double mean_force = 0;                ///< [N]
  long chains_by_third[3] = {0, 0, 0};  ///< lower, middle, upper third of the height
  long strong_by_third[3] = {0, 0, 0};
  double max_force_by_third[3] = {0, 0, 0};
  double coordination = 0;  ///< mean number of touching particles per particle [-]
  /// Resultant contact force of each particle: mean |cos| of its angle to the vertical, and
  /// the fractions mostly vertical (|Fz| > |F_radial|) and pointing outward radially.
  double resultant_mean_abs_cos = 0, resultant_vertical_fraction = 0,
         resultant_outward_fraction = 0;
  double resultant_mean = 0;  ///< mean magnitude [N]
  /// Force on particles (particle_forces), over the particles with at least one contact: the
  /// largest and the mean norm of the vector sum of their contact forces (about the weight
  /// for a particle at rest), and of the sum of their contact forces' magnitudes (which grows
  /// with the load the particle carries) [N].
  long particles_in_contact = 0;
  double particle_resultant_max = 0, particle_resultant_mean = 0;
  double particle_magnitude_sum_max = 0, particle_magnitude_sum_mean = 0;
  std::vector<double> porosity_by_height;  ///< bottom to top, equal slices of the height
};

/// Motion between two states (`from` -> `to`).
struct MotionStats {
  std::string from, to;
  /// By third of the height at `from` (lower, middle, upper): displacements [m], rotation
  /// angles [rad] and the mean angular speed (rotation angle / elapsed time) [rad/s].
  double max_displacement[3] = {0, 0, 0}, mean_displacement[3] = {0, 0, 0};
  double mean_vertical_displacement[3] = {0, 0, 0};
  double max_rotation[3] = {0, 0, 0}, mean_rotation[3] = {0, 0, 0};
  double mean_angular_speed[3] = {0, 0, 0};
};

/// Contact forces summed per particle (body) over its particle-particle and particle-wall
/// contacts: the vector sum Σ F (the resultant; at rest it balances the weight) and the sum of
/// magnitudes Σ |F| (how much force passes through the particle). Σ |F| >= |Σ F|, with
/// equality for a particle with one contact.
struct ParticleForces {
  std::vector<dem::Vec3> resultant;   ///< Σ F per body [N]
  std::vector<double> magnitude_sum;  ///< Σ |F| per body [N]
  std::vector<int> contacts;          ///< number of contacts per body
};

/// \pre every contact's body_i (and body_j >= 0) is < n_bodies.
ParticleForces particle_forces(const std::vector<dem::ContactRecord>& contacts, int n_bodies);

/// Motion of the tracked particles (trajectories.csv) from their first to their last sample,
/// by third of the bed height h0 at the first sample (lower, middle, upper).
struct TrackedMotion {
  long count[3] = {0, 0, 0};
  double max_displacement[3] = {0, 0, 0};            ///< |p_last - p_first| [m]
  double mean_displacement[3] = {0, 0, 0};           ///< [m]
  double mean_vertical_displacement[3] = {0, 0, 0};  ///< z_last - z_first [m]
};
TrackedMotion tracked_motion(const std::vector<TrajectorySample>& samples, double h0);

/// The particles whose paths are recorded: of those with |y| <= slab / 2 (the vertical section
/// the plots draw), `count` evenly spread over their rank by height (all of them if fewer);
/// ids ascending. Deterministic in its inputs.
std::vector<std::int32_t> choose_tracked(const std::vector<dem::Vec3>& body_pos, int count,
                                         double slab);

/// Statistics of one snapshot. body_volume: solid volume per body [m^3].
MicroState analyse_state(const StateSnapshot& s, const CompressionRun& run, double strong_fraction,
                         int height_bins);
MotionStats analyse_motion(const StateSnapshot& a, const StateSnapshot& b);
/// Rotation angle [rad] taking orientation a to b, in [0, pi].
double rotation_angle(const dem::Quat& a, const dem::Quat& b);

/// Index of the snapshot whose strain is closest to `strain`.
std::size_t nearest_snapshot(const std::vector<StateSnapshot>& s, double strain);

}  // namespace pipelines

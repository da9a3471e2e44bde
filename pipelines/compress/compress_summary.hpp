#pragma once
/// \file summary.json of a compression run as a typed record: the one schema, with its one
/// writer (to_json) and reader (from_json). `gangue compress` fills it from the run,
/// `gangue run` and `gangue sweep` read it back; nobody looks keys up by hand.
///
/// Fields carry the units of the file (mm, MPa, kN ... as their names say), so that a
/// summary read back and written again is the same text.

#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/run_records.hpp"

namespace pipelines {

/// Lower, middle and upper third of the bed height.
using Thirds = std::array<double, 3>;

struct SummaryClass {
  std::array<double, 2> resolved_mm{};  ///< resolved size range [mm]
  double table_percent = 0;             ///< Talbol class fraction [%]
  double target_kg = 0, mass_kg = 0;    ///< [kg]
  double percent = 0;                   ///< of the sample's mass [%]
  int count = 0;
};

/// One (sieve class, shape class) cell of the sample: what was drawn and from where
/// (particle_factory.hpp, CellStats).
struct SummaryCell {
  std::array<double, 2> sieve_mm{};  ///< resolved size range [mm]
  std::string shape;
  double target_ratio = 0;  ///< share by number within the sieve class [-]
  int count = 0;
  double mass_kg = 0;
  std::vector<std::pair<std::string, int>> templates;  ///< name, particles drawn
  std::string source;                                  ///< measured, parametric or file
  std::string fallback;                                ///< "" or the fallback taken
};

struct SummarySample {
  std::uint64_t particles = 0;
  long spheres = 0;
  long sphere_particles = 0;  ///< fines drawn as single spheres (shapes.sphere_below)
  double mass_kg = 0, solid_volume_m3 = 0, mean_size_mm = 0, largest_length_mm = 0;
  std::array<int, core::kNumShapeClasses> shape_count{};  ///< in class order
  std::vector<SummaryClass> classes;
  std::vector<SummaryCell> cells;
};

/// The levelling of the top before loading (compression.level_stress); stress_kPa 0: none.
struct SummaryLevelling {
  double stress_kPa = 0;
  double height_before_mm = 0, top_max_before_mm = 0;  ///< the bed as deposited
  double platen_mm = 0;  ///< the levelling platen's face when it carried the stress
  long steps = 0;
  double wall_s = 0;
};

struct SummaryBed {
  double height_mm = 0;
  std::string height_rule;
  double top_max_mm = 0, porosity = 0, dry_density_kg_m3 = 0;
  double deposition_time_s = 0;
  long deposition_steps = 0;
  double deposition_wall_s = 0, final_rms_speed_m_s = 0;
  /// The saved bed this run was loaded from (`gangue compress --from-bed`), "" if deposited
  /// here; then the deposition figures are those of the re-settling under this configuration.
  std::string from_bed;
  SummaryLevelling levelling;  ///< summary.json `bed.levelling`, present if levelled
};

struct SummaryDem {
  double dt_s = 0, rayleigh_time_min_s = 0, dt_over_rayleigh = 0;
  long spheres = 0;
  std::vector<std::string> warnings;
};

/// Quasi-static checks over the loaded rows.
struct SummaryQuasiStatic {
  std::string rule;
  double inertial_number_max = 0, inertial_number_mean = 0, kinetic_elastic_ratio_max = 0;
};

/// A stress drop of the curve (find_stress_drops): [at its peak, at its lowest].
struct SummaryStressDrop {
  std::array<double, 2> strain{}, stress_MPa{}, floor_stress_MPa{}, elastic_J{};
  double kinetic_J_peak = 0, kinetic_J_max = 0;
  /// "skeleton": the floor stress fell by at least half the platen stress's fraction (the load
  /// path through the bed gave way); "platen": it fell less (the platen lost its grains while
  /// the bed stayed loaded).
  std::string reading;
};

struct SummaryLoading {
  double rate_m_s = 0, initial_height_mm = 0, target_stress_MPa = 0;
  bool target_reached = false;
  std::string stop_reason;
  double final_stress_MPa = 0, final_strain = 0, final_porosity = 0;
  double final_floor_stress_MPa = 0;   ///< floor force / drum area at the end
  double final_dry_density_kg_m3 = 0;  ///< mass / (drum area x bed height) at the end
  double platen_diameter_mm = 0;       ///< the drum's (full platen) or an indenter's
  std::string stress_rule;             ///< how `stress` is defined
  double seating_stress_kPa = 0;       ///< the curve starts when the platen carries this
  double approach_mm = 0;              ///< platen travel from the highest grain to seating
  /// platen height at seating above the bed's mean surface (H0) [mm]: > 0 when protruding
  /// grains carry the platen first
  double seated_above_mean_mm = 0;
  long steps = 0;
  double wall_s = 0;
  SummaryQuasiStatic quasi_static;
  std::vector<SummaryStressDrop> stress_drops;  ///< drops of more than 10 % of their peak
};

struct SummaryModulus {
  std::array<double, 2> stress_MPa{};  ///< interval [MPa]
  std::array<double, 2> strain{};      ///< [-] (NaN: not reached)
  double modulus_MPa = 0;              ///< (NaN: not reached)
};

/// Strain at a fixed stress (the `strain_at` table).
struct SummaryStrainAt {
  double stress_MPa = 0;
  double strain = 0;  ///< NaN: not reached
};

struct SummaryTypicalPoint {
  std::string name;
  double strain = 0, stress_MPa = 0;
};

struct SummaryExperimentPoint {
  double stress_MPa = 0, strain_measured = 0, strain_simulated = 0, relative_error = 0;
};

struct SummaryExperiment {
  std::string file;
  double relative_error_max = 0, relative_error_mean = 0;  ///< NaN if no point compared
  std::vector<SummaryExperimentPoint> points;
};

/// One analysed state (force chains, structure).
struct SummaryState {
  std::string state;
  double strain = 0, stress_MPa = 0, height_mm = 0;
  long force_chains = 0, strong_chains = 0, weak_chains = 0;
  long particle_pairs = 0;                            ///< distinct particle pairs in contact
  long strong_chains_mean = 0, weak_chains_mean = 0;  ///< Radjai's mean-force split
  double strong_fraction = 0;
  double max_contact_force_N = 0, max_wall_contact_force_N = 0, mean_contact_force_N = 0;
  double coordination_number = 0;
  std::array<long, 3> chains_by_third{}, strong_by_third{};
  Thirds max_force_by_third_N{};
  double resultant_mean_N = 0, resultant_mean_abs_cos_to_vertical = 0,
         resultant_mostly_vertical_fraction = 0, resultant_radially_outward_fraction = 0;
  std::vector<double> porosity_by_height;
  /// Force on particles over those with a contact (MicroState): |Σ F| and Σ |F| [N].
  long particles_in_contact = 0;
  double particle_vector_sum_max_N = 0, particle_vector_sum_mean_N = 0;
  double particle_magnitude_sum_max_N = 0, particle_magnitude_sum_mean_N = 0;
};

/// Motion range of the tracked particles (trajectories.csv) from seating to the final state,
/// by third of the initial bed height H0, and of all particles beside it.
struct SummaryMotionRange {
  std::string rule;
  std::string file;  ///< "trajectories.csv"
  long particles = 0, interval_steps = 0, samples_per_particle = 0;
  double interval_s = 0;
  std::array<long, 3> count{};  ///< tracked particles per third
  Thirds max_displacement_mm{}, mean_displacement_mm{}, mean_vertical_displacement_mm{};
  Thirds all_max_displacement_mm{}, all_mean_displacement_mm{};  ///< every particle
};

/// A row of Table 4 (the study's micro table): at the analysis.stresses states when there
/// are any (the study's 0.1 / 1.1 / 1.78 / 3.7 MPa for its samples), else at the typical points.
struct SummaryTable4Row {
  std::string point;  ///< state label ("stress 1.1 MPa", or "A", "B", ...)
  double stress_MPa = 0, strain = 0;
  long contacts = 0;  ///< sphere-sphere contacts in compression (the study's EDEM count)
  long particle_pairs = 0;
  double max_contact_force_N = 0;
  /// Strong / weak: above / at or below 1/3 (analysis.strong_fraction) of this state's largest
  /// particle-particle force (the study's rule); and above / below the mean force (Radjai 1998).
  long strong = 0, weak = 0, strong_mean = 0, weak_mean = 0;
  double mean_contact_force_N = 0;
};

struct SummaryMotion {
  std::string from, to;
  Thirds max_displacement_mm{}, mean_displacement_mm{}, mean_vertical_displacement_mm{};
  Thirds max_rotation_deg{}, mean_angular_speed_rad_s{};
};

/// Our value beside the study's at one stress.
struct SummaryStudyValue {
  double stress_MPa = 0;
  double study = 0, ours = 0;  ///< ours NaN: that state was not reached or not analysed
};

/// One strain point: E_R = |strain - strain_study| / strain_study.
struct SummaryStudyPoint {
  double stress_MPa = 0, strain_study = 0, strain = 0, E_R = 0;
};

/// Fig. 5 "force on particles" beside ours: the largest Σ |F| and |Σ F| of a particle.
struct SummaryStudyParticleForce {
  double stress_MPa = 0;
  double study = 0, magnitude_sum_max = 0, vector_sum_max = 0;  ///< [N]; ours NaN if absent
};

/// `comparison.study`: the run beside the source study (analysis.compare_study).
struct SummaryStudy {
  std::string source;
  std::string denominator;  ///< how E_R is formed
  std::vector<SummaryStudyPoint> points;
  double mean_E_R = 0, max_E_R = 0;                      ///< over the points reached (NaN if none)
  double study_own_mean_E_R = 0, study_own_max_E_R = 0;  ///< the study's simulation vs lab
  std::vector<SummaryStudyValue> contacts, max_contact_force_N;
  std::vector<SummaryStudyParticleForce> particle_force_N;
  /// Fig. 7's motion range (largest displacement of a tracked particle) of the upper and the
  /// lower third [mm]: the study's and ours (NaN: no tracked particle there).
  double motion_upper_study_mm = 0, motion_lower_study_mm = 0;
  double motion_upper_mm = 0, motion_lower_mm = 0;
  double porosity_bed = 0, porosity_final = 0;  ///< ours (the study gives none) [-]
};

/// One hold of a stress program (stress_program.hpp, HoldStats), in the file's units.
struct SummaryHold {
  int step = 0;
  double target_MPa = 0, hold_s = 0;
  double mean_stress_MPa = 0;  ///< over the last `rest_fraction` of the hold (NaN: no row)
  double error_percent = 0, overshoot_percent = 0;
  double settling_time_s = 0;  ///< NaN: not settled within the band at the hold's end
  double strain_settled = 0, strain_end = 0, creep_strain = 0;
  int rows = 0;
  bool complete = false;
};

/// `stress_control`: the servo platen and its program's holds (compression.control = "stress").
struct SummaryStressControl {
  double servo_max_speed_m_s = 0, servo_relaxation = 0;
  double settle_band_percent = 0;  ///< settled: |stress - target| within this % of the target
  double rest_fraction = 0;        ///< mean stress over this last part of each hold [-]
  std::vector<SummaryHold> holds;
};

/// Everything in summary.json. Optional parts (absent keys) are empty vectors / nullopt.
struct CompressSummary {
  std::string config;
  SummarySample sample;
  SummaryBed bed;
  SummaryDem dem;
  SummaryLoading loading;
  std::vector<SummaryModulus> moduli;
  std::vector<SummaryStrainAt> strain_at;
  std::vector<SummaryTypicalPoint> typical_points;
  std::optional<SummaryExperiment> experiment;
  std::vector<SummaryState> states;
  std::vector<SummaryTable4Row> table4;
  std::vector<SummaryMotion> motion;
  std::optional<SummaryMotionRange> motion_range;      ///< absent without tracked particles
  std::optional<SummaryStressControl> stress_control;  ///< stress-controlled runs only
  std::optional<SummaryStudy> study;                   ///< comparison.study
  std::optional<std::vector<std::string>> plot_files, vtk_files;  ///< files.plots / files.vtk

  /// strain_at for `stress_MPa`; NaN if absent or not reached.
  double strain_at_MPa(double stress_MPa) const;
};

/// The summary of an analysed run (files.* left empty: the writers fill them).
CompressSummary make_compress_summary(const CompressSpec& spec, const CompressionRun& run,
                                      const MacroAnalysis& macro,
                                      const std::vector<MicroState>& micro,
                                      const std::vector<MotionStats>& motion,
                                      const std::string& config_name);

/// The run beside the source study's points (compress/study.hpp): strain at its four stresses
/// with E_R each and mean, contacts and largest contact force at its analysed states.
SummaryStudy compare_with_study(const CompressSummary& s, const CompressionRun& run);

/// The JSON schema: NaN is written as null and read back as NaN.
nlohmann::json to_json(const CompressSummary& s);
/// \throws nlohmann::json::exception on a missing key or a wrong type.
CompressSummary compress_summary_from_json(const nlohmann::json& j);

/// Reads OUT/summary.json. \throws std::runtime_error naming the file (missing, not JSON,
/// unexpected content).
CompressSummary read_compress_summary(const std::filesystem::path& file);

/// The closing report for the terminal.
std::string summary_text(const CompressSummary& s, const std::filesystem::path& out);

}  // namespace pipelines

#pragma once
/// \file The `gangue compress` configuration: read, validated and resolved into plain
/// structs before anything runs. Every key is documented in docs/compress.md.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/compress/sample_spec.hpp"
#include "pipelines/compress/stress_program.hpp"

namespace pipelines {

/// The steel drum (a floor plane, an inner cylinder, a top platen).
struct DrumSpec {
  double diameter = 0.120;  ///< inner diameter [m]
  double height = 0.200;    ///< [m]
};

/// How the top platen loads: at a set speed, or as a servo wall following a stress program.
enum class LoadControl { kDisplacement, kStress };

/// Loading by the top platen: displacement control (at `rate` to `target_stress`) or stress
/// control (a servo platen following `program`).
struct LoadingSpec {
  LoadControl control = LoadControl::kDisplacement;  ///< compression.control
  double rate = 0.1;  ///< platen speed [m/s], > 0 (stress control: the approach speed)
  /// Stress control: the steps, in order (ascending stresses); empty under displacement.
  std::vector<StressStep> program;
  /// Stress control: the servo platen's speed limit [m/s]; 0 = `rate` (so the servo never
  /// loads faster than the displacement test, and approaches at its speed).
  double servo_max_speed = 0;
  /// Stress control: alpha, the fraction of the force error closed per step, (0, 1]. 1, not
  /// dem's scenario default 0.5: the bed behind the platen is far softer than its contacts, and
  /// on the CI sample 0.5 never came within 1 % of a 1 MPa hold (1 did, docs/compress.md).
  double servo_relaxation = 1.0;
  /// Diameter of the loading platen [m]; 0 = the drum's (the lab's full platen). The study's
  /// simulation loads with a 60 mm indenter in the 120 mm drum. In (0, drum diameter].
  double platen_diameter = 0;
  /// The platen "carries load" from the first curve row whose platen stress reaches this
  /// [Pa]: strain and the curve start there (the seating load of an oedometer test).
  double seating_stress = 5e3;
  /// Levelling of the top before loading [Pa]; 0 = none. A platen of the drum's diameter
  /// comes down from the highest grain at level_speed until its stress (force / drum area)
  /// has reached this over 5 rows, is lifted off, and the bed settles again (the deposition
  /// rule) and is measured after: the lab levels its sample before the test. Below the
  /// target stress (the first program step's under stress control).
  double level_stress = 0;
  double level_speed = 0;        ///< the levelling platen's speed [m/s]; 0 = compression.rate
  double target_stress = 4.5e6;  ///< stop at this platen stress [Pa] (displacement control)
  double max_strain = 0.4;       ///< or at this strain [-]
  /// Strain between rows of stress_strain.csv [-]; under stress control rows are taken every
  /// record_strain x H0 / rate of time (the displacement test's row interval).
  double record_strain = 0.0005;
  double snapshot_strain = 0.004;  ///< strain between stored states for the micro analysis [-]
};

/// Macro and micro analysis.
struct AnalysisSpec {
  std::vector<double> stresses;                 ///< extra states for the micro analysis [Pa]
  std::vector<double> moduli_breaks{1e6, 4e6};  ///< stress interval limits for E_s [Pa]
  int typical_points = 4;              ///< A, B, C, D: breakpoints of a piecewise-linear fit
  std::filesystem::path experimental;  ///< optional CSV of a measured curve (stress, strain)
  double strong_fraction = 1.0 / 3.0;  ///< strong chain: force > fraction x max force [-]
  double section_thickness = 0;        ///< slab of the force-chain picture [m]; 0 = 2 x mean size
  int height_bins = 10;
  /// Set the run beside the source study's published points (compress/study.hpp) in
  /// summary.json (`comparison.study`), the terminal report, report.md and the curve plot.
  bool compare_study = false;  ///< porosity-by-height slices [-]
  /// Tracked particles whose paths are sampled (trajectories.csv, trajectories.png): this
  /// many of the section's particles, spread over the bed height; 0 = none.
  int trajectory_particles = 40;
  long trajectory_interval_steps = 1000;  ///< loading steps between path samples, >= 1
};

/// Thickness of the vertical section |y| < slab / 2 that the plots draw and the tracked
/// particles are chosen from [m]: analysis.section_thickness, or 2 x the mean size if 0.
inline double section_slab(const AnalysisSpec& a, double mean_size) {
  return a.section_thickness > 0 ? a.section_thickness : 2.0 * mean_size;
}

/// Files written besides stress_strain.csv and summary.json.
struct OutputSpec {
  bool plots = true;
  bool vtk = true;
  bool vtk_contacts = true;
  /// Strain between frames of the loading animation (animation_*.pvd); 0 = none [-].
  double vtk_animation_strain = 0.01;
};

/// Checkpoints (`gangue compress --resume`); both intervals may be active.
struct CheckpointSpec {
  double wall_interval = 600;  ///< wall-clock time between checkpoint files [s]; 0 = never
  long step_interval = 0;      ///< simulated steps between checkpoint files; 0 = never
};

/// The sample (SampleSpec: materials, settings, sample.*, grading.*, shapes.*) and the test.
struct CompressSpec : SampleSpec {
  std::string wall_material_name = "steel";  ///< drum.material
  DrumSpec drum;
  int wall_material = 0;
  DepositionSpec deposition;
  LoadingSpec loading;
  AnalysisSpec analysis;
  OutputSpec output;
  CheckpointSpec checkpoint;
};

/// Checks every rule of docs/compress.md on a spec (however it was made).
/// \throws SpecError naming the key.
void validate(const CompressSpec& s);

/// Reads the whole configuration (a key left out keeps the struct's default), validates it
/// and refuses unknown keys. \throws ConfigError naming the file, key and value.
CompressSpec read_compress_spec(const Config& cfg);

}  // namespace pipelines

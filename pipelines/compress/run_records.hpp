#pragma once
/// \file The records a compression run produces (bed, curve rows, stored states, the whole
/// run) and the identity of a run. Plain data shared by compression (which fills them),
/// checkpoint (which saves and restores them) and the analysis and writers (which read them),
/// so that none of these includes another.

#include <cstdint>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/compress/particle_factory.hpp"

namespace pipelines {

/// The packed bed after deposition.
struct BedState {
  double time = 0;  ///< deposition time simulated [s]
  long steps = 0;
  double wall_seconds = 0;  ///< [s]
  double rms_speed = 0;     ///< at the end [m/s]
  /// Bed height [m]: the mean over a grid of 10 x 10 columns (those inside 0.8 drum radius)
  /// of the highest sphere top in each column (the mean surface). The one bed height: H0,
  /// strain, porosity and dry density all use it.
  double height = 0;
  double top_max = 0;      ///< highest sphere top [m]
  double porosity = 0;     ///< 1 - solid volume / (drum area x height) [-]
  double dry_density = 0;  ///< particle mass / (drum area x height) [kg/m^3]
  /// Levelling of the top before loading (compression.level_stress; all 0 if not levelled).
  /// The fields above are those of the levelled bed, settled again.
  double level_stress = 0;          ///< the full platen's stress when it was lifted off [Pa]
  double level_height_before = 0;   ///< mean surface before levelling [m]
  double level_top_max_before = 0;  ///< highest sphere top before levelling [m]
  double level_platen_z = 0;        ///< the levelling platen's face then [m]
  double level_end_time = 0;        ///< simulated time when it was lifted off [s]
  long level_steps = 0;             ///< steps of the levelling platen's travel
  double level_wall_seconds = 0;    ///< [s]
};

/// One row of stress_strain.csv; forces averaged over the steps since the previous row.
struct CurvePoint {
  long step = 0;
  double time = 0;      ///< since the start of loading [s]
  double platen_z = 0;  ///< [m]
  /// Platen travel since it first carried load (seating) / H0, the bed height [-].
  double strain = 0;
  double stress = 0;           ///< platen force / platen area [Pa]
  double stress_bottom = 0;    ///< floor force / drum area [Pa]
  double height = 0;           ///< bed height H0 (1 - strain) [m]
  double porosity = 0;         ///< 1 - solid volume / (drum area x bed height) [-]
  double kinetic = 0;          ///< kinetic energy (translational + rotational) [J]
  double elastic = 0;          ///< elastic energy in the contacts [J]
  double inertial_number = 0;  ///< I = (v/H) d_mean sqrt(rho / sigma), H the bed height [-]
  long contacts = 0;           ///< sphere-sphere contacts
  /// Stress control: the program's target platen stress at the row's end [Pa]; 0 under
  /// displacement control.
  double target_stress = 0;
};

/// A stored state for the micro analysis, plots and VTK.
struct StateSnapshot {
  std::string label;  ///< "initial", "strain 0.040", "stress 2 MPa", "final"
  long step = 0;
  double time = 0, strain = 0, stress = 0, platen_z = 0;
  std::vector<dem::Vec3> body_pos, body_vel, body_omega;
  std::vector<dem::Quat> body_quat;
  std::vector<dem::Vec3> body_contact_force;  ///< resultant of contact forces on each body [N]
  std::vector<dem::Vec3> sphere_pos;
  std::vector<dem::ContactRecord> contacts;
};

/// One sample of a tracked particle's path (trajectories.csv).
struct TrajectorySample {
  long step = 0;               ///< loading step (as CurvePoint::step)
  double time = 0;             ///< since the start of loading [s]
  double strain = 0;           ///< [-] at this step
  std::int32_t body = 0;       ///< body id
  dem::Vec3 position;          ///< centre of mass [m]
  dem::Vec3 angular_velocity;  ///< [rad/s]
  /// Largest speed |v| at the ends of the steps since the previous sample (at the first
  /// sample: its speed then) [m/s].
  double max_speed = 0;
};

/// Everything a run produces.
struct CompressionRun {
  ParticleSet particles;
  BedState bed;
  std::vector<CurvePoint> curve;
  std::vector<StateSnapshot> snapshots;
  /// Frames of the loading animation (output.vtk_animation_strain): the snapshot fields
  /// without the contact list.
  std::vector<StateSnapshot> animation;
  double drum_radius = 0;     ///< [m]
  double area = 0;            ///< drum cross-section [m^2]
  double platen_radius = 0;   ///< [m] (the drum's for a full platen)
  double platen_area = 0;     ///< [m^2]
  double initial_height = 0;  ///< H0: the bed height after deposition (BedState::height) [m]
  /// The saved bed the run was loaded from (`gangue compress --from-bed`); "" if deposited.
  std::string bed_file;
  double seating_z = 0;  ///< platen height when it first carried load [m]
  double mean_size = 0;  ///< mean sieve size by number [m]
  double dt = 0, rayleigh_time = 0;
  int n_spheres = 0;
  std::vector<double> sphere_radius;
  std::vector<int32_t> sphere_body;
  std::vector<int32_t> body_first_sphere, body_sphere_count;
  std::vector<dem::Wall> walls;  ///< as at the end of the run
  /// Tracked particles (body ids, chosen at seating) and their paths, sampled every
  /// trajectory_interval loading steps from seating on, and at the final state.
  std::vector<std::int32_t> tracked;
  std::vector<TrajectorySample> trajectory;  ///< by step, then in the order of `tracked`
  long trajectory_interval = 0;              ///< [steps]
  /// Loop state: each tracked particle's largest speed since the last sample [m/s], at
  /// seating and as restored from a checkpoint; while the run steps, dem holds them
  /// (dem::System::watch_speeds) and a checkpoint takes them from there.
  std::vector<double> tracked_max_speed;
  int platen_wall = 0, floor_wall = 0, drum_wall = 0;
  bool stress_controlled = false;  ///< compression.control = "stress" (a servo platen)
  bool target_reached = false;     ///< the target stress (or the end of the stress program)
  std::string stop_reason;
  long loading_steps = 0;
  double loading_wall_seconds = 0;
  std::vector<std::string> warnings;
};

/// Identity of the run a checkpoint belongs to (written into every checkpoint; a resume
/// refuses a configuration whose resolved text hashes differently).
struct RunIdentity {
  std::string config_file;             ///< absolute path of the configuration
  std::vector<std::string> overrides;  ///< --set key=value, in order
  std::uint64_t config_hash = 0;       ///< FNV-1a of Config::resolved_toml()
  std::uint64_t seed = 0;
  /// A saved bed (`gangue compress --deposit-only`): sample_hash() of the particles it holds;
  /// 0 in a checkpoint.
  std::uint64_t sample_hash = 0;
};

}  // namespace pipelines

#pragma once
/// \file The DEM system: rigid bodies (single spheres and multi-sphere clumps) with
/// Hertz-Mindlin contacts and rolling friction against each other and analytic walls.
///
/// System owns the state and the run's settings and calls the rooms of the step in order
/// (dem/README.md): integrate.hpp (kicks, drift, rotation, sphere placement),
/// neighbour_list.hpp (pair table, wall candidates, springs, rebuild rule),
/// contact_forces.hpp (pair and wall kernels, fixed-order gather) with the law chosen in
/// contact_model.hpp. Results do not depend on the number of OpenMP threads.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/body_arrays.hpp"
#include "dem/contact_forces.hpp"
#include "dem/contact_model.hpp"
#include "dem/inertia.hpp"
#include "dem/material.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/sphere_arrays.hpp"
#include "dem/vec3.hpp"
#include "dem/walls.hpp"

namespace dem {

/// Numerical failure during a run (non-finite state), with step, time and body.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Run-wide settings.
struct Settings {
  Vec3 gravity{0.0, 0.0, -9.81};  ///< [m/s^2]
  double dt = 0.0;                ///< time step [s]; 0 = dt_fraction x smallest Rayleigh time
  double dt_fraction = 0.2;       ///< fraction of the Rayleigh time used when dt = 0 [-]
  double skin = 0.0;              ///< Verlet skin [m]; 0 = a quarter of the mean sphere radius
  /// Skin of the pair table the kernels walk, as a fraction of `skin` (neighbour_list.hpp,
  /// two levels), in (0, 1]; 1 = the one-level list.
  double inner_skin_fraction = 0.25;
  RollingModel rolling = RollingModel::kEdemCdt;
  ContactLaw contact_law = ContactLaw::kHertzMindlin;  ///< chosen once (contact_model.hpp)
  /// Sphere-sphere kernel: the scalar reference or the SIMD batch (contact_forces.hpp).
  PairKernel pair_kernel = PairKernel::kScalar;
  int finite_check_interval = 100;  ///< steps between non-finite and contact time-step checks
  /// Load-aware step: every finite_check_interval steps, warn once when dt exceeds this
  /// fraction of the critical step 2 sqrt(m*/k_n) of the stiffest current contact
  /// (k_n = 2 E* sqrt(R* delta) for Hertz). 0 = no check. docs/physics.md gives the margin.
  double contact_dt_fraction = 0.2;
};

/// A rigid template: spheres in the body frame plus mass properties.
struct BodyTemplate {
  std::string name;
  std::vector<Vec3> centers;         ///< sphere centres [m], template frame
  std::vector<double> radii;         ///< [m]
  bool has_mass_properties = false;  ///< false: computed from the sphere union (converged)
  MassProperties mass;               ///< [kg], [m], [kg m^2] in the template frame
  /// Density the mass properties refer to [kg/m^3]; a body of another material density gets
  /// them scaled by the ratio. 0 = absolute values, never rescaled.
  double mass_density = 0.0;
};

/// Placement of one body.
struct BodyState {
  Vec3 position;          ///< centre of mass [m] (for a sphere: its centre)
  Quat orientation;       ///< template frame -> world
  Vec3 velocity;          ///< [m/s]
  Vec3 angular_velocity;  ///< [rad/s], world frame
};

/// Wall time spent in each phase of step() since initialize() [s] (steady clock, read once
/// per phase per step: ~0.1 us a step). For profiling; never affects the results.
struct PhaseTimes {
  double rebuild = 0;    ///< neighbour and wall candidate lists, contact layout
  double pairs = 0;      ///< sphere-sphere kernel
  double gather = 0;     ///< per-body sums with the wall kernel
  double integrate = 0;  ///< half kicks, drift, rotation, sphere placement
  double other = 0;      ///< wall programs and servos, finite checks
  double total() const { return rebuild + pairs + gather + integrate + other; }
};

/// Energy bookkeeping [J].
struct Energy {
  double kinetic_translational = 0, kinetic_rotational = 0, potential = 0, elastic = 0;
  double total() const { return kinetic_translational + kinetic_rotational + potential + elastic; }
};

class System {
 public:
  System(Settings settings, MaterialTable materials);

  /// Adds a template; returns its index. \throws std::invalid_argument (radius <= 0, empty).
  int add_template(const BodyTemplate& t);
  /// Adds a single sphere body of the given material; returns the body index.
  /// \throws std::invalid_argument for radius <= 0 or non-finite state.
  int add_sphere(double radius, int material, const BodyState& s);
  /// Adds a clump body of template `tmpl`; position = centre of mass. Returns the body index.
  int add_clump(int tmpl, int material, const BodyState& s);
  /// Adds a wall; returns its index.
  int add_wall(const Wall& w);

  /// Validates, mixes the materials, picks dt, builds the neighbour list and the first forces.
  /// Must be called once after adding everything and before step().
  /// \throws std::invalid_argument (missing interaction, dt too large, no bodies).
  void initialize();
  /// Advances n steps. \throws SimulationError on a non-finite state.
  void step(int n = 1);

  // --- state ---------------------------------------------------------------------------
  double time() const { return time_; }
  long step_count() const { return step_; }
  double dt() const { return dt_; }
  double rayleigh_time_min() const { return rayleigh_min_; }
  const Settings& settings() const { return settings_; }
  const MaterialTable& materials() const { return materials_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  int n_bodies() const { return bodies_.size(); }
  int n_spheres() const { return spheres_.size(); }
  int n_walls() const { return static_cast<int>(walls_.size()); }
  long n_rebuilds() const { return neighbours_.n_rebuilds(); }
  /// Refreshes of the pair table between rebuilds (neighbour_list.hpp, two levels).
  long n_list_refreshes() const { return neighbours_.n_refreshes(); }
  /// Entries of the pair table the kernels walk, and of the outer list it is refreshed from.
  std::size_t n_listed_pairs() const { return neighbours_.n_pairs(); }
  std::size_t n_outer_pairs() const { return neighbours_.n_outer_pairs(); }
  /// Wall time per phase of step() so far.
  const PhaseTimes& phase_times() const { return phase_times_; }

  /// Body arrays, indexed by body index (== the order of add_*; the run keeps it).
  const std::vector<Vec3>& body_position() const { return bodies_.position; }
  const std::vector<Vec3>& body_velocity() const { return bodies_.velocity; }
  const std::vector<Vec3>& body_angular_velocity() const { return bodies_.angular_velocity; }
  const std::vector<Quat>& body_orientation() const { return bodies_.orientation; }
  const std::vector<Vec3>& body_force() const { return bodies_.force; }
  const std::vector<Vec3>& body_torque() const { return bodies_.torque; }
  const std::vector<double>& body_mass() const { return bodies_.mass; }
  /// Principal moments of inertia [kg m^2] and the body-frame orientation they refer to.
  const std::vector<Vec3>& body_inertia() const { return bodies_.inertia; }
  const std::vector<int32_t>& body_template() const { return bodies_.template_index; }
  const std::vector<int32_t>& body_first_sphere() const { return bodies_.first_sphere; }
  const std::vector<int32_t>& body_sphere_count() const { return bodies_.n_spheres; }
  /// Sphere arrays, indexed by sphere index.
  const std::vector<Vec3>& sphere_position() const { return spheres_.position; }
  const std::vector<double>& sphere_radius() const { return spheres_.radius; }
  const std::vector<int32_t>& sphere_body() const { return spheres_.body; }
  const std::vector<int32_t>& sphere_material() const { return spheres_.material; }
  const std::vector<Wall>& walls() const { return walls_; }
  const BodyTemplate& body_template_data(int t) const { return templates_.at(t); }
  int n_templates() const { return static_cast<int>(templates_.size()); }
  /// Net force exerted BY the particles ON wall w in the last step [N].
  Vec3 wall_force(int w) const { return forces_.wall_force().at(w); }
  /// Per wall, the sum of wall_force() over the steps since reset_wall_force_sums() (or
  /// initialize()) [N x steps], added step by step in order: a caller that averages a
  /// platen's force over many steps can make them in one step(n) call.
  const std::vector<Vec3>& wall_force_sums() const { return wall_force_sum_; }
  void reset_wall_force_sums();

  /// Watches the speed of `bodies`: each one's largest |v| at the end of a step since this
  /// call or reset_watched_speeds(), starting from `start` (one per body; empty = zeros)
  /// [m/s]. Bitwise the speeds a caller reads after each of n step(1) calls, so a run can
  /// make them in one step(n). \throws std::out_of_range (a body index), invalid_argument.
  void watch_speeds(std::vector<int32_t> bodies, std::vector<double> start = {});
  const std::vector<int32_t>& watched_bodies() const { return watched_; }
  const std::vector<double>& watched_max_speeds() const { return watched_max_; }
  void reset_watched_speeds();

  /// Moves wall w (a translation only, e.g. a platen); its velocity stays as set.
  void set_wall_position(int w, const Vec3& point) { walls_.at(w).point = point; }
  void set_wall_velocity(int w, const Vec3& v) { walls_.at(w).velocity = v; }
  /// Sets the radius of wall w [m] (a platen disc widened to the drum's and back); the
  /// neighbour and wall candidate lists are rebuilt at once (contact history kept), so a
  /// wider disc reaches every sphere it may touch. \throws std::invalid_argument as
  /// validate(Wall).
  void set_wall_radius(int w, double radius);
  /// Sets or switches the force control of plane wall w (a platen that becomes a servo, a
  /// new target); the speed follows it from the end of the next step. Switched off, the
  /// wall keeps its last velocity. \throws std::invalid_argument as validate(Wall).
  void set_wall_servo(int w, const ServoControl& servo);
  /// Sets only the target force of servo wall w [N] (a stress program's update before each
  /// step), with no copy and validation of the whole wall; the response is set_wall_servo's
  /// with the same target. \throws std::invalid_argument when wall w has no servo control
  /// or target_force_N is not finite and >= 0.
  void set_wall_servo_target(int w, double target_force_N);
  /// Sets the state of body b (velocities and pose), e.g. to freeze a bed.
  void set_body_velocity(int b, const Vec3& v, const Vec3& w);
  /// Makes body b a fixed particle: it stays where it is, at rest, and acts on others
  /// through its contacts (a rough floor of glued spheres, a fixed obstacle).
  void fix_body(int b);
  bool body_fixed(int b) const { return bodies_.fixed.at(b) != 0; }
  /// The touching contact with the smallest critical step now (the load-aware step check).
  StiffestContact stiffest_contact() const;

  /// Every sphere-sphere and sphere-wall contact of the current state.
  std::vector<ContactRecord> contacts() const;
  /// Number of sphere-sphere contacts with overlap > 0.
  long n_pair_contacts() const;
  Energy energy() const;
  /// Bytes held by the per-sphere, per-body, per-pair and per-wall-contact arrays.
  std::size_t memory_bytes() const;

  // --- checkpoint support: raw access to all state that evolves -------------------------
  struct RawState {
    double time;
    long step;
    std::vector<Vec3> pos, vel, omega, angmom, force, torque;
    std::vector<Quat> quat;
    std::vector<Vec3> wall_points;
    /// Wall velocities [m/s] (servo walls set theirs each step); empty = keep the current.
    std::vector<Vec3> wall_velocities;
    std::vector<int32_t> pair_i, pair_j;
    std::vector<Vec3> pair_spring;
    std::vector<int32_t> wall_sphere, wall_index;  ///< keys of wall_spring
    std::vector<Vec3> wall_spring;
  };
  RawState raw_state() const;
  /// Restores a state from raw_state() of a system built the same way. Rebuilds the lists.
  void restore(const RawState& s);

 private:
  void rebuild();
  void check_finite() const;
  void check_contact_time_step();
  void update_servo_walls();
  void apply_wall_programs();
  /// After a step's gather: the wall force sums and the watched speeds (pending: the
  /// step's second half kick is still to be made, by the next kick_drift()).
  void observe_step(bool kick_pending);

  Settings settings_;
  MaterialTable materials_;
  std::vector<BodyTemplate> templates_;
  std::vector<Wall> walls_;
  std::vector<std::string> warnings_;
  bool initialized_ = false;
  double dt_ = 0.0, rayleigh_min_ = 0.0, time_ = 0.0, max_radius_ = 0.0, min_radius_ = 0.0;
  long step_ = 0;
  bool contact_dt_warned_ = false;
  PhaseTimes phase_times_;
  std::vector<Vec3> wall_force_sum_;
  std::vector<int32_t> watched_;
  std::vector<double> watched_max_;

  BodyArrays bodies_;
  SphereArrays spheres_;  // offsets in the body's principal frame
  NeighbourList neighbours_;
  ContactForces forces_;
};

}  // namespace dem

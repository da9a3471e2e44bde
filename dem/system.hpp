#pragma once
/// \file The DEM system: rigid bodies (single spheres and multi-sphere clumps) in structure-of-
/// arrays layout, Hertz-Mindlin contacts with rolling friction, analytic walls, cell-list
/// neighbour search with a Verlet skin, velocity-Verlet (central difference) integration.
///
/// Every body is a rigid set of spheres; a plain sphere is a body with one sphere. Forces are
/// evaluated per sphere pair into a flat pair table and then gathered per body in a fixed
/// order, so results do not depend on the number of OpenMP threads.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/inertia.hpp"
#include "dem/material.hpp"
#include "dem/vec3.hpp"
#include "dem/walls.hpp"

namespace dem {

/// Numerical failure during a run (non-finite state), with step, time and body.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Rolling friction variants.
enum class RollingModel {
  kEdemCdt,     ///< default: tau_i = -mu_r F_n R_i w_i/|w_i| (EDEM, source study eq. 6)
  kLiggghtsCdt  ///< LIGGGHTS `cdt`: tau_i = -mu_r F_n R* w_rel/|w_rel|, w_rel = w_i - w_j
};

/// Run-wide settings.
struct Settings {
  Vec3 gravity{0.0, 0.0, -9.81};  ///< [m/s^2]
  double dt = 0.0;                ///< time step [s]; 0 = dt_fraction x smallest Rayleigh time
  double dt_fraction = 0.2;       ///< fraction of the Rayleigh time used when dt = 0 [-]
  double skin = 0.0;              ///< Verlet skin [m]; 0 = 0.1 x smallest sphere radius... see .cpp
  RollingModel rolling = RollingModel::kEdemCdt;
  int finite_check_interval = 100;  ///< steps between non-finite checks
};

/// A rigid template: spheres in the body frame plus mass properties.
struct BodyTemplate {
  std::string name;
  std::vector<Vec3> centers;     ///< sphere centres [m], template frame
  std::vector<double> radii;     ///< [m]
  bool has_mass_properties = false;  ///< false: computed from the sphere union (converged)
  MassProperties mass;           ///< [kg], [m], [kg m^2] in the template frame
  /// Density the mass properties refer to [kg/m^3]; a body of another material density gets
  /// them scaled by the ratio. 0 = absolute values, never rescaled.
  double mass_density = 0.0;
};

/// Placement of one body.
struct BodyState {
  Vec3 position;     ///< centre of mass [m] (for a sphere: its centre)
  Quat orientation;  ///< template frame -> world
  Vec3 velocity;     ///< [m/s]
  Vec3 angular_velocity;  ///< [rad/s], world frame
};

/// One contact, for output and analysis.
struct ContactRecord {
  int body_i = -1;     ///< body id of i
  int body_j = -1;     ///< body id of j, or -1 for a wall
  int wall = -1;       ///< wall index, or -1 for a particle pair
  int sphere_i = -1;   ///< sphere index of i
  int sphere_j = -1;   ///< sphere index of j (-1 for a wall)
  Vec3 point;          ///< contact point [m]
  Vec3 normal;         ///< unit normal from j (or the wall) to i
  double overlap = 0;  ///< [m]
  Vec3 force;          ///< total force on i [N]
  double normal_force = 0;  ///< F . n [N]
  double tangential_force = 0;  ///< |F - (F . n) n| [N]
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
  int n_bodies() const { return static_cast<int>(body_pos_.size()); }
  int n_spheres() const { return static_cast<int>(sph_pos_.size()); }
  int n_walls() const { return static_cast<int>(walls_.size()); }
  long n_rebuilds() const { return n_rebuilds_; }

  /// Body arrays, indexed by body index (== the order of add_*; the run keeps it).
  const std::vector<Vec3>& body_position() const { return body_pos_; }
  const std::vector<Vec3>& body_velocity() const { return body_vel_; }
  const std::vector<Vec3>& body_angular_velocity() const { return body_omega_; }
  const std::vector<Quat>& body_orientation() const { return body_quat_; }
  const std::vector<Vec3>& body_force() const { return body_force_; }
  const std::vector<Vec3>& body_torque() const { return body_torque_; }
  const std::vector<double>& body_mass() const { return body_mass_; }
  /// Principal moments of inertia [kg m^2] and the body-frame orientation they refer to.
  const std::vector<Vec3>& body_inertia() const { return body_inertia_; }
  const std::vector<int32_t>& body_template() const { return body_template_; }
  const std::vector<int32_t>& body_first_sphere() const { return body_first_; }
  const std::vector<int32_t>& body_sphere_count() const { return body_nsph_; }
  /// Sphere arrays, indexed by sphere index.
  const std::vector<Vec3>& sphere_position() const { return sph_pos_; }
  const std::vector<double>& sphere_radius() const { return sph_radius_; }
  const std::vector<int32_t>& sphere_body() const { return sph_body_; }
  const std::vector<int32_t>& sphere_material() const { return sph_mat_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const BodyTemplate& body_template_data(int t) const { return templates_.at(t); }
  int n_templates() const { return static_cast<int>(templates_.size()); }
  /// Net force exerted BY the particles ON wall w in the last step [N].
  Vec3 wall_force(int w) const { return wall_force_.at(w); }

  /// Moves wall w (a translation only, e.g. a platen); its velocity stays as set.
  void set_wall_position(int w, const Vec3& point) { walls_.at(w).point = point; }
  void set_wall_velocity(int w, const Vec3& v) { walls_.at(w).velocity = v; }
  /// Sets the state of body b (velocities and pose), e.g. to freeze a bed.
  void set_body_velocity(int b, const Vec3& v, const Vec3& w);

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
    std::vector<int32_t> pair_i, pair_j;
    std::vector<Vec3> pair_spring;
    std::vector<int32_t> wall_sphere, wall_index;  ///< keys of wall_spring
    std::vector<Vec3> wall_spring;
  };
  RawState raw_state() const;
  /// Restores a state from raw_state() of a system built the same way. Rebuilds the lists.
  void restore(const RawState& s);

 private:
  void update_sphere_positions();
  double place_spheres(int b);
  void rebuild_if_needed(double max_sphere_d2);
  void build_neighbours();
  void build_wall_candidates();
  void compute_pair_forces();
  void gather_and_kick(bool kick);
  void kick_drift();
  void check_finite() const;
  Vec3 omega_from_angmom(int b) const;

  Settings settings_;
  MaterialTable materials_;
  std::vector<BodyTemplate> templates_;
  std::vector<Wall> walls_;
  std::vector<std::string> warnings_;
  bool initialized_ = false;
  double dt_ = 0.0, rayleigh_min_ = 0.0, skin_ = 0.0, time_ = 0.0;
  long step_ = 0, n_rebuilds_ = 0;

  // Body arrays (structure of arrays).
  std::vector<Vec3> body_pos_, body_vel_, body_omega_, body_angmom_, body_force_, body_torque_;
  std::vector<Quat> body_quat_;
  std::vector<double> body_mass_, body_inv_mass_;
  std::vector<Vec3> body_inertia_, body_inv_inertia_;
  std::vector<int32_t> body_first_, body_nsph_, body_template_;

  // Sphere arrays. Offsets are in the body's principal frame.
  std::vector<Vec3> sph_pos_, sph_offset_, sph_pos_at_build_;
  std::vector<double> sph_radius_;
  std::vector<int32_t> sph_body_, sph_mat_;
  std::vector<uint8_t> sph_single_;  // 1: the sphere is a whole body (lever along the normal)

  // Pair table (half neighbour list, CSR by first sphere): i < j, different bodies.
  std::vector<int32_t> pair_start_;  // n_spheres + 1
  std::vector<int32_t> pair_j_;
  std::vector<uint8_t> pair_active_;  // overlapping at the last force evaluation
  std::vector<Vec3> pair_spring_;
  // Per sphere: force and torque of the pairs of its own row (the i side), summed in the kernel.
  std::vector<Vec3> row_force_, row_torque_;
  // The j side of every pair, stored in body order (CSR by body_ref_start_): pair k writes
  // its force on j and torque on j's body to slot pair_slot_[k], so each body then reads one
  // contiguous range in a fixed order. Zero for pairs not in contact.
  std::vector<int32_t> pair_slot_, body_ref_start_;
  std::vector<Vec3> jside_force_, jside_torque_;

  // Sphere-wall candidates (within the skin at the last build), CSR by sphere, wall index
  // ascending: tangential spring and last force per entry.
  std::vector<int32_t> wall_start_, wall_id_;
  std::vector<Vec3> wall_spring_, wall_contact_force_;
  std::vector<Vec3> wall_point_at_build_;
  std::vector<Vec3> wall_force_;

  // Cell list scratch.
  std::vector<int32_t> cell_start_, cell_sorted_, sph_cell_;
  double max_radius_ = 0.0;
};

}  // namespace dem

#pragma once
/// \file Per-body state of a run, structure of arrays: rigid bodies (a plain sphere is a body
/// with one sphere), indexed by body index (the order of System::add_*; a run keeps it).

#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

/// Rigid bodies, one contiguous array per field. Plain data: System owns it, the integrator
/// advances it, the contact kernels read its pose and velocities and write force and torque.
struct BodyArrays {
  std::vector<Vec3> position;           ///< centre of mass [m]
  std::vector<Vec3> velocity;           ///< [m/s]
  std::vector<Vec3> angular_velocity;   ///< omega, world frame [rad/s]
  std::vector<Vec3> angular_momentum;   ///< L, world frame [kg m^2/s] (clumps)
  std::vector<Vec3> force;              ///< total force of the last evaluation [N]
  std::vector<Vec3> torque;             ///< total torque about the centre of mass [N m]
  std::vector<Quat> orientation;        ///< principal frame -> world
  std::vector<double> mass, inv_mass;   ///< [kg], [1/kg]
  std::vector<Vec3> inertia;            ///< principal moments [kg m^2]
  std::vector<Vec3> inv_inertia;        ///< their inverses [1/(kg m^2)]
  std::vector<int32_t> first_sphere;    ///< index of the body's first sphere
  std::vector<int32_t> n_spheres;       ///< its sphere count (contiguous from first_sphere)
  std::vector<int32_t> template_index;  ///< template, or -1 for a plain sphere
  /// 1: a fixed body. It never moves (the integrator skips it) but its spheres have contacts;
  /// against it the contact's effective mass is the other body's mass, as against a wall.
  std::vector<uint8_t> fixed;

  int size() const { return static_cast<int>(position.size()); }
  /// omega = R I^-1 R^T L for body b [rad/s].
  Vec3 omega_from_angular_momentum(int b) const {
    const Quat& q = orientation[b];
    return rotate(q, hadamard(inv_inertia[b], rotate_inverse(q, angular_momentum[b])));
  }
};

}  // namespace dem

#pragma once
/// \file What every contact law takes and returns: the kinematics of one contact and the
/// force it produces. The laws themselves are pure functions in contact_<law>.hpp, chosen
/// in contact_model.hpp.

#include "dem/vec3.hpp"

namespace dem {

/// Geometry and relative motion of one contact, all in the world frame.
struct ContactKinematics {
  Vec3 normal;     ///< unit normal, from partner j towards body i [-]
  double overlap;  ///< delta_n > 0 [m]
  Vec3 v_rel;      ///< velocity of i's contact point minus j's [m/s]
  double r_star;   ///< effective radius R* [m] (sphere radius against a wall)
  double m_star;   ///< effective mass m* [kg] (body mass against a wall)
};

/// Force on body i [N] and the normal force magnitude used for friction limits.
struct ContactForce {
  Vec3 force;           ///< total contact force on i [N]
  double normal_force;  ///< F_n (elastic + damping) [N], positive when repulsive
  bool sliding;         ///< Coulomb cap acted this step
};

/// Elastic energy stored in one contact [J], by part (summed in this order).
struct ContactEnergy {
  double normal = 0.0;      ///< [J]
  double tangential = 0.0;  ///< [J]
};

}  // namespace dem

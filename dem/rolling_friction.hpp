#pragma once
/// \file Rolling friction laws, as pure functions. Which lever and which angular velocity
/// they get is the RollingModel (contact_model.hpp).

#include <cmath>

#include "dem/vec3.hpp"

namespace dem {

/// Constant directional torque rolling friction on body i [N m]  (EDEM standard rolling
/// friction; source study eq. 6): tau_i = -mu_r F_n R_i omega_i / |omega_i|, with R_i the
/// distance from the contact point to i's centre of mass and omega_i i's own angular velocity.
/// Zero when omega_i = 0 or F_n <= 0.
inline Vec3 rolling_torque_cdt(double mu_r, double normal_force, double lever, const Vec3& omega) {
  const double w2 = norm2(omega);
  if (w2 <= 0.0 || normal_force <= 0.0 || mu_r <= 0.0) return {};
  return (-mu_r * normal_force * lever / std::sqrt(w2)) * omega;
}

}  // namespace dem

#pragma once
/// \file Hertz-Mindlin (no-slip) contact law as EDEM and LIGGGHTS define it, as pure functions.
///
/// Choices that change measured results (documented in docs/physics.md):
///  * The total normal force (elastic + damping) is NOT clipped at zero: near the end of a
///    damped contact it may turn briefly attractive. This is what EDEM and LIGGGHTS (default
///    `limitForce off`) do, and it is what makes the rebound restitution equal the input e for
///    the damping below; clipping it would raise e = 0.16 to about 0.30.
///  * Coulomb: the tangential force (spring + damping) is capped at mu_s * max(F_n, 0). When the
///    cap acts the contact slides: the force is mu_s F_n along the trial force, the tangential
///    damping is dropped, and the spring is reset to the length that alone gives the cap.

#include <cmath>

#include "dem/contact.hpp"
#include "dem/material.hpp"
#include "dem/vec3.hpp"

namespace dem {

/// sqrt(5/6) * 2: the factor of the EDEM damping coefficient.
inline constexpr double kTwoSqrtFiveSixths = 1.8257418583505538;

/// Hertz normal elastic force [N]: F = 4/3 E* sqrt(R*) delta^(3/2)  (Johnson 1985, eq. 4.23).
/// \pre overlap >= 0 [m], r_star > 0 [m], e_star > 0 [Pa]
inline double hertz_normal_force(double overlap, double r_star, double e_star) {
  return (4.0 / 3.0) * e_star * std::sqrt(r_star * overlap) * overlap;
}

/// Elastic energy stored in a Hertz contact [J]: 8/15 E* sqrt(R*) delta^(5/2).
inline double hertz_normal_energy(double overlap, double r_star, double e_star) {
  return (8.0 / 15.0) * e_star * std::sqrt(r_star * overlap) * overlap * overlap;
}

/// Hertz contact duration of an elastic head-on impact [s] (Johnson 1985, eq. 11.24):
/// t_c = 2.87 (m*^2 / (R* E*^2 v0))^(1/5).
inline double hertz_contact_time(double m_star, double r_star, double e_star, double v0) {
  return 2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * v0), 0.2);
}

/// Maximum overlap of an elastic impact [m]: (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5).
inline double hertz_max_overlap(double m_star, double r_star, double e_star, double v0) {
  return std::pow(15.0 * m_star * v0 * v0 / (16.0 * e_star * std::sqrt(r_star)), 0.4);
}

/// Static overlap under a steady normal load F [m]: (F / (4/3 E* sqrt(R*)))^(2/3).
inline double hertz_static_overlap(double force, double r_star, double e_star) {
  return std::pow(force / ((4.0 / 3.0) * e_star * std::sqrt(r_star)), 2.0 / 3.0);
}

/// Hertz-Mindlin (no-slip) with EDEM damping; updates the tangential spring in place.
/// F_n = 4/3 E* sqrt(R*) delta^(3/2) - 2 sqrt(5/6) beta sqrt(S_n m*) v_n,  S_n = 2 E* sqrt(R*
/// delta) F_t = -S_t xi_t - 2 sqrt(5/6) beta sqrt(S_t m*) v_t,  S_t = 8 G* sqrt(R* delta), with
/// beta <= 0 (so both damping terms oppose the motion) and xi_t the tangential spring displacement,
/// first rotated into the current tangent plane (keeping its length), then advanced by v_t dt.
/// \param spring  in/out tangential displacement xi_t [m], carried between steps
inline ContactForce hertz_mindlin(const ContactKinematics& k, const PairParams& p, double dt,
                                  Vec3& spring) {
  const Vec3& n = k.normal;
  const double a = std::sqrt(k.r_star * k.overlap);  // contact radius / sqrt(...) factor
  const double s_n = 2.0 * p.e_star * a;
  const double s_t = 8.0 * p.g_star * a;
  const double v_n = dot(k.v_rel, n);  // < 0 when approaching
  const Vec3 v_t = k.v_rel - v_n * n;

  const double f_elastic = (4.0 / 3.0) * p.e_star * a * k.overlap;
  const double damp_n = -kTwoSqrtFiveSixths * p.beta * std::sqrt(s_n * k.m_star);
  const double damp_t =
      damp_n * p.stiffness_ratio_sqrt;  // sqrt(S_t m*) = sqrt(S_n m*) sqrt(S_t/S_n)
  const double f_n = f_elastic - damp_n * v_n;

  // Rotate the stored spring into the current tangent plane, keeping its length.
  const double old_len2 = norm2(spring);
  if (old_len2 > 0.0) {
    spring -= dot(spring, n) * n;
    const double new_len2 = norm2(spring);
    if (new_len2 > 0.0) spring *= std::sqrt(old_len2 / new_len2);
  }
  spring += dt * v_t;

  Vec3 f_t = -s_t * spring - damp_t * v_t;
  const double cap = p.mu_s * (f_n > 0.0 ? f_n : 0.0);
  const double f_t2 = norm2(f_t);
  bool sliding = false;
  if (f_t2 > cap * cap) {
    sliding = true;
    if (f_t2 > 0.0) {
      f_t *= cap / std::sqrt(f_t2);
    }
    spring = (s_t > 0.0) ? (-1.0 / s_t) * f_t : Vec3{};
  }
  return {f_n * n + f_t, f_n, sliding};
}

}  // namespace dem

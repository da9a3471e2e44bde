#pragma once
/// \file The one place a contact law is chosen.
///
/// A model is a stateless type that adapts one law's pure kernel (contact_<law>.hpp) to the
/// kernel loops of contact_forces.cpp, which take it as a template parameter: the law is
/// picked once per call by with_contact_model(), outside the loops, so the inner loop has no
/// virtual call and the compiler inlines the law. A model provides
///   - `force(kin, pair, dt, history)` -> ContactForce, updating the per-contact history
///     (one Vec3 per contact, carried by the neighbour list across rebuilds);
///   - `energy(overlap, r_star, pair, history)` -> ContactEnergy stored in the contact;
///   - `normal_stiffness(overlap, r_star, pair)` -> dF_n/d delta [N/m], for time-step checks;
///   - `normal_damping(overlap, r_star, m_star, pair)` -> dF_n/d v_n [N s/m] (servo walls).
/// Adding a law: its kernel header, a model type here, its entry in ContactLaw,
/// contact_law_name() and with_contact_model(), and its test (see dem/README.md).

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "dem/contact.hpp"
#include "dem/contact_hertz_mindlin.hpp"
#include "dem/material.hpp"
#include "dem/vec3.hpp"

namespace dem {

/// Normal/tangential contact laws.
enum class ContactLaw {
  kHertzMindlin,  ///< default: Hertz-Mindlin (no-slip), EDEM damping, Coulomb cap
};

/// Rolling friction variants (both constant directional torque, rolling_friction.hpp).
enum class RollingModel {
  kEdemCdt,     ///< default: tau_i = -mu_r F_n R_i w_i/|w_i| (EDEM, source study eq. 6)
  kLiggghtsCdt  ///< LIGGGHTS `cdt`: tau_i = -mu_r F_n R* w_rel/|w_rel|, w_rel = w_i - w_j
};

/// Hertz-Mindlin (no-slip) as EDEM and LIGGGHTS define it (contact_hertz_mindlin.hpp). The
/// history is the tangential spring displacement xi_t [m].
struct HertzMindlinModel {
  static ContactForce force(const ContactKinematics& k, const PairParams& p, double dt,
                            Vec3& spring) {
    return hertz_mindlin(k, p, dt, spring);
  }
  /// Normal: 8/15 E* sqrt(R*) delta^(5/2); tangential: 1/2 S_t |xi_t|^2, S_t = 8 G* sqrt(R* delta).
  static ContactEnergy energy(double overlap, double r_star, const PairParams& p,
                              const Vec3& spring) {
    return {hertz_normal_energy(overlap, r_star, p.e_star),
            0.5 * 8.0 * p.g_star * std::sqrt(r_star * overlap) * norm2(spring)};
  }
  /// S_n = 2 E* sqrt(R* delta) [N/m].
  static double normal_stiffness(double overlap, double r_star, const PairParams& p) {
    return 2.0 * p.e_star * std::sqrt(r_star * overlap);
  }
  /// -2 sqrt(5/6) beta sqrt(S_n m*) [N s/m] (>= 0).
  static double normal_damping(double overlap, double r_star, double m_star, const PairParams& p) {
    return -kTwoSqrtFiveSixths * p.beta * std::sqrt(normal_stiffness(overlap, r_star, p) * m_star);
  }
};

/// Name of a law as scenario files write it.
inline std::string_view contact_law_name(ContactLaw law) {
  switch (law) {
    case ContactLaw::kHertzMindlin:
      return "hertz_mindlin";
  }
  return "unknown";
}

/// The law of a name. \throws std::invalid_argument listing the known names.
inline ContactLaw contact_law_from_name(std::string_view name) {
  if (name == "hertz_mindlin") return ContactLaw::kHertzMindlin;
  throw std::invalid_argument("contact law '" + std::string(name) +
                              "' is not known; expected \"hertz_mindlin\"");
}

/// Calls f(Model{}) with the model type of `law` and returns its result: the one switch
/// from a run-time choice to a compile-time one.
template <class F>
decltype(auto) with_contact_model(ContactLaw law, F&& f) {
  switch (law) {
    case ContactLaw::kHertzMindlin:
      return f(HertzMindlinModel{});
  }
  throw std::invalid_argument("unknown contact law " + std::to_string(static_cast<int>(law)));
}

}  // namespace dem

#pragma once
/// \file Time-step estimates: the Rayleigh time of a sphere.

#include <cmath>

namespace dem {

/// Rayleigh time of a sphere [s]: pi R sqrt(rho / G) / (0.1631 nu + 0.8766)  (EDEM, LIGGGHTS).
inline double rayleigh_time(double radius, double density, double shear_modulus,
                            double poisson_ratio) {
  return 3.141592653589793 * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

}  // namespace dem

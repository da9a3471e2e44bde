#pragma once
/// \file Rigid-body mass properties: symmetric 3x3 eigen-decomposition and the mass, centre of
/// mass and inertia tensor of a union of overlapping spheres (exact along z, converged in x, y).

#include <array>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

/// Symmetric 3x3 matrix stored row-major.
using Mat3 = std::array<double, 9>;

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations.
struct Eigen3x3 {
  Vec3 values;    ///< ascending eigenvalues
  Quat rotation;  ///< maps the eigenvector frame to the input frame (columns = eigenvectors)
};
/// \pre a symmetric; the returned frame is right-handed.
Eigen3x3 symmetric_eigen(const Mat3& a);

/// Mass properties of a rigid body.
struct MassProperties {
  double volume = 0.0;  ///< [m^3]
  double mass = 0.0;    ///< [kg]
  Vec3 center_of_mass;  ///< [m], in the frame of the input
  Mat3 inertia{};       ///< inertia tensor about the centre of mass [kg m^2], input frame
};

/// Mass properties of the union of spheres of one density [kg/m^3] (overlaps counted once).
/// Along z each (x, y) column is integrated exactly (union of chord intervals); the x-y plane
/// by the midpoint rule on a grid refined until the volume and inertia change by less than
/// rel_tol between refinements.
/// \throws std::invalid_argument for an empty set, a radius <= 0 or density <= 0;
/// \throws std::runtime_error if not converged at the finest grid.
MassProperties sphere_union_mass_properties(const std::vector<Vec3>& centers,
                                            const std::vector<double>& radii, double density,
                                            double rel_tol = 1e-4);

/// Mass properties of the spheres summed as if they did not overlap (the peers' convention:
/// LAMMPS rigid/small and YADE clumps by default). Exists for benchmark parity only.
MassProperties sphere_sum_mass_properties(const std::vector<Vec3>& centers,
                                          const std::vector<double>& radii, double density);

}  // namespace dem

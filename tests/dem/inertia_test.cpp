#include "dem/inertia.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dem {
namespace {

TEST(SymmetricEigen, DiagonalisesARotatedDiagonalMatrix) {
  // A = R diag(1, 2, 3) R^T with R a rotation about (1, 1, 1).
  const Quat q = quat_from_rotation_vector({0.3, 0.3, 0.3});
  Mat3 a{};
  const Vec3 d{1, 2, 3};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k = 0; k < 3; ++k) {
        Vec3 ek{};
        if (k == 0) ek.x = 1;
        if (k == 1) ek.y = 1;
        if (k == 2) ek.z = 1;
        const Vec3 col = rotate(q, ek);
        s += col[r] * d[k] * col[c];
      }
      a[r * 3 + c] = s;
    }
  const Eigen3x3 e = symmetric_eigen(a);
  EXPECT_NEAR(e.values.x, 1.0, 1e-12);
  EXPECT_NEAR(e.values.y, 2.0, 1e-12);
  EXPECT_NEAR(e.values.z, 3.0, 1e-12);
  // Rotating the principal axes back must reproduce A.
  for (int k = 0; k < 3; ++k) {
    Vec3 ek{};
    if (k == 0) ek.x = 1;
    if (k == 1) ek.y = 1;
    if (k == 2) ek.z = 1;
    const Vec3 axis = rotate(e.rotation, ek);
    Vec3 av{};
    av.x = a[0] * axis.x + a[1] * axis.y + a[2] * axis.z;
    av.y = a[3] * axis.x + a[4] * axis.y + a[5] * axis.z;
    av.z = a[6] * axis.x + a[7] * axis.y + a[8] * axis.z;
    EXPECT_NEAR(norm(av - e.values[k] * axis), 0.0, 1e-12);
  }
}

TEST(SphereUnion, SingleSphereIsExact) {
  const MassProperties p = sphere_union_mass_properties({{1, 2, 3}}, {0.5}, 1000.0);
  EXPECT_NEAR(p.mass, 1000.0 * 4.0 / 3.0 * std::numbers::pi * 0.125, 1e-9);
  EXPECT_NEAR(p.inertia[0], 0.4 * p.mass * 0.25, 1e-12);
}

TEST(SphereUnion, TwoOverlappingSpheresMatchTheLensFormula) {
  const double r = 1.0, d = 1.0;
  const MassProperties p = sphere_union_mass_properties({{0, 0, 0}, {d, 0, 0}}, {r, r}, 1.0);
  const double lens = std::numbers::pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
  const double exact = 2 * 4.0 / 3.0 * std::numbers::pi * r * r * r - lens;
  EXPECT_NEAR(p.volume / exact, 1.0, 2e-4);
  EXPECT_NEAR(p.center_of_mass.x, 0.5, 1e-6);
  // Summing sphere volumes would overstate it by the lens.
  const MassProperties sum = sphere_sum_mass_properties({{0, 0, 0}, {d, 0, 0}}, {r, r}, 1.0);
  EXPECT_GT(sum.volume, p.volume * 1.1);
}

TEST(SphereUnion, DisjointSpheresMatchTheParallelAxisSum) {
  const std::vector<Vec3> c{{0, 0, 0}, {3, 0, 0}};
  const std::vector<double> r{1.0, 0.5};
  const MassProperties u = sphere_union_mass_properties(c, r, 2.0);
  const MassProperties s = sphere_sum_mass_properties(c, r, 2.0);
  EXPECT_NEAR(u.mass / s.mass, 1.0, 2e-4);
  for (int k : {0, 4, 8}) EXPECT_NEAR(u.inertia[k] / s.inertia[k], 1.0, 5e-4);
}

TEST(SphereUnion, RefusesBadInput) {
  EXPECT_THROW(sphere_union_mass_properties({}, {}, 1.0), std::invalid_argument);
  EXPECT_THROW(sphere_union_mass_properties({{0, 0, 0}}, {-1.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(sphere_union_mass_properties({{0, 0, 0}}, {1.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dem

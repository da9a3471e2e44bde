#include "clump/parametric.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "clump/mass_properties.hpp"

namespace clump {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Parametric, EveryClassIsAClosedSolidWithTheRequestedDimensions) {
  const double L = 40, I = 25, S = 12;  // mm
  for (ShapeClass c : {ShapeClass::kCone, ShapeClass::kPrism, ShapeClass::kEllipsoid,
                       ShapeClass::kSheet, ShapeClass::kCylinder}) {
    const TriMesh m = make_parametric_mesh(c, L, I, S);
    const MeshReport r = check_mesh(m);
    EXPECT_TRUE(r.ok()) << to_string(c) << ": " << r.describe();
    const auto bb = bounding_box(m);
    const Eigen::Vector3d ext = (bb.row(1) - bb.row(0)).transpose();
    EXPECT_NEAR(ext.x(), L, 0.02 * L) << to_string(c);
    EXPECT_NEAR(ext.y(), I, 0.02 * I) << to_string(c);
    EXPECT_NEAR(ext.z(), S, 0.02 * S) << to_string(c);
    EXPECT_EQ(parse_shape_class(to_string(c)), c);
  }
  EXPECT_THROW(make_parametric_mesh(ShapeClass::kCone, 1, 2, 3), std::invalid_argument);
  EXPECT_THROW(parse_shape_class("blob"), std::invalid_argument);
}

TEST(Parametric, VolumesMatchTheirClosedForms) {
  ParametricOptions o;
  o.n_around = 256;
  o.rounding = 1e-3;  // nearly sharp
  // Elliptic cylinder pi a b L; sheet box L I S; triangular prism L I S / 2; cone pi a b L / 3.
  const double L = 10, I = 4, S = 2;
  EXPECT_NEAR(mesh_mass_properties(make_parametric_mesh(ShapeClass::kCylinder, L, I, S, o)).volume /
                  (kPi * 2 * 1 * L),
              1.0, 2e-3);
  EXPECT_NEAR(mesh_mass_properties(make_parametric_mesh(ShapeClass::kSheet, L, I, S, o)).volume /
                  (L * I * S),
              1.0, 2e-3);
  EXPECT_NEAR(mesh_mass_properties(make_parametric_mesh(ShapeClass::kPrism, L, I, S, o)).volume /
                  (L * I * S / 2),
              1.0, 2e-3);
  EXPECT_NEAR(mesh_mass_properties(make_parametric_mesh(ShapeClass::kCone, L, I, S, o)).volume /
                  (kPi * 2 * 1 * L / 3),
              1.0, 5e-3);
  // Fully rounded sheet: a box shrunk by rho plus a ball (Steiner formula for convex bodies):
  // V = abc + rho (2ab + 2bc + 2ca) + pi rho^2 (a + b + c) + 4/3 pi rho^3 with core edges a, b, c.
  ParametricOptions r;
  r.rounding = 1.0;
  r.n_around = 256;
  const double rho = S / 2, a = L - 2 * rho, b = I - 2 * rho, c = S - 2 * rho;
  const double steiner = a * b * c + rho * 2 * (a * b + b * c + c * a) +
                         kPi * rho * rho * (a + b + c) + 4.0 / 3.0 * kPi * rho * rho * rho;
  EXPECT_NEAR(
      mesh_mass_properties(make_parametric_mesh(ShapeClass::kSheet, L, I, S, r)).volume / steiner,
      1.0, 3e-3);
}

TEST(Loft, StackedCirclesMakeACylinder) {
  std::vector<Eigen::MatrixX2d> rings;
  std::vector<double> z;
  for (int s = 0; s < 5; ++s) {
    Eigen::MatrixX2d c(200, 2);
    for (int i = 0; i < 200; ++i)
      c.row(i) << 2 * std::cos(-2 * kPi * i / 200), 2 * std::sin(-2 * kPi * i / 200);
    rings.push_back(c);  // clockwise: the loft must re-orient
    z.push_back(3.0 * s);
  }
  const TriMesh m = loft_outlines(rings, z, 128);
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).describe();
  EXPECT_NEAR(mesh_mass_properties(m).volume / (kPi * 4 * 12), 1.0, 2e-3);
}

TEST(Loft, SilhouettesOfTwoRectanglesMakeABox) {
  Eigen::MatrixX2d plan(4, 2), side(4, 2);
  plan << 0, 0, 6, 0, 6, 2, 0, 2;
  side << 0, 0, 6, 0, 6, 1, 0, 1;
  const TriMesh m = loft_silhouettes(plan, side, 64, 64);
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).describe();
  // Superellipse (n = 8) sections fill 0.9 of their rectangle; the cosine-spaced ends lose a bit.
  const double v = mesh_mass_properties(m).volume;
  EXPECT_GT(v, 0.85 * 12);
  EXPECT_LT(v, 12.0);
}

// Issue 12's check: the loft of a box's plan and side within 2 % in volume, with sections that
// fill their rectangle (a high exponent); an exponent of 2 gives an elliptic section, 1 a rhombus.
TEST(Loft, SilhouetteSectionsFollowTheirExponent) {
  Eigen::MatrixX2d plan(4, 2), side(4, 2);
  plan << 0, 0, 6, 0, 6, 2, 0, 2;
  side << 0, 0, 6, 0, 6, 1, 0, 1;
  for (const auto& [p, fill] :
       {std::pair{40.0, 1.0}, std::pair{2.0, kPi / 4}, std::pair{1.0, 0.5}}) {
    const TriMesh m = loft_silhouettes(plan, side, 64, 128, p);
    EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).describe();
    EXPECT_NEAR(mesh_mass_properties(m).volume / (12 * fill), 1.0, 0.02) << "exponent " << p;
  }
  EXPECT_THROW(loft_silhouettes(plan, side, 64, 64, 0.5), std::invalid_argument);
}

TEST(Loft, ResampledOutlineIsCounterClockwiseAndEvenlySpaced) {
  Eigen::MatrixX2d sq(4, 2);
  sq << 0, 0, 0, 1, 1, 1, 1, 0;  // clockwise unit square
  const Eigen::MatrixX2d r = resample_outline(sq, 40);
  double area2 = 0;
  for (int i = 0; i < 40; ++i) area2 += r(i, 0) * r((i + 1) % 40, 1) - r((i + 1) % 40, 0) * r(i, 1);
  EXPECT_NEAR(area2 / 2, 1.0, 1e-9);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR((r.row((i + 1) % 40) - r.row(i)).norm(), 0.1, 1e-9);
}

}  // namespace
}  // namespace clump

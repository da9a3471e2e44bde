#include "clump/mass_properties.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "clump/parametric.hpp"
#include "test_util.hpp"

namespace clump {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(MassProperties, BoxMatchesClosedForm) {
  const double a = 2, b = 3, c = 5, rho = 7;
  const MassProperties mp = mesh_mass_properties(testing::box(a, b, c), rho);
  const double m = rho * a * b * c;
  EXPECT_NEAR(mp.volume, a * b * c, 1e-12);
  EXPECT_NEAR(mp.mass, m, 1e-10);
  EXPECT_NEAR((mp.center_of_mass - Eigen::Vector3d(a / 2, b / 2, c / 2)).norm(), 0, 1e-12);
  // I_xx = m (b^2 + c^2) / 12 etc., no products of inertia.
  EXPECT_NEAR(mp.inertia(0, 0), m * (b * b + c * c) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia(1, 1), m * (a * a + c * c) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia(2, 2), m * (a * a + b * b) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia(0, 1), 0, 1e-9);
  EXPECT_NEAR(mp.inertia(1, 2), 0, 1e-9);
  EXPECT_NEAR(mp.inertia(0, 2), 0, 1e-9);
}

TEST(MassProperties, RotatedTranslatedCubeHasTheSameMoments) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const TriMesh m = transformed(testing::box(1, 1, 1), R, Eigen::Vector3d(-1e3, 2e3, 5e2), 1.0);
  const MassProperties mp = mesh_mass_properties(m);
  EXPECT_NEAR(mp.volume, 1.0, 1e-9);
  // A cube's inertia is isotropic: m a^2 / 6 in every frame.
  EXPECT_NEAR((mp.inertia - Eigen::Matrix3d::Identity() / 6.0).norm(), 0, 1e-7);
}

TEST(MassProperties, BoxPrincipalMomentsAscend) {
  const MassProperties mp = mesh_mass_properties(testing::box(1, 2, 3));
  EXPECT_NEAR(mp.principal_moments[0], 6.0 * (1 + 4) / 12, 1e-12);  // axis z: m (a^2+b^2)/12
  EXPECT_NEAR(mp.principal_moments[2], 6.0 * (4 + 9) / 12, 1e-12);
}

TEST(MassProperties, IcosphereConvergesToTheSphere) {
  const TriMesh s = make_icosphere(5);  // 20480 faces, vertices on the unit sphere
  const MassProperties mp = mesh_mass_properties(s);
  // Inscribed polyhedron: volume error O(h^2); at this resolution below 0.1 %.
  EXPECT_NEAR(mp.volume / (4.0 / 3.0 * kPi), 1.0, 1e-3);
  EXPECT_LT(mp.volume, 4.0 / 3.0 * kPi);
  EXPECT_NEAR(mp.center_of_mass.norm(), 0, 1e-12);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(mp.principal_moments[i] / (0.4 * 4.0 / 3.0 * kPi), 1.0, 2e-3);
}

TEST(MassProperties, EllipsoidMatchesClosedFormAndAffineScaling) {
  const double a = 2, b = 1, c = 0.5;
  const TriMesh s = make_icosphere(5);
  TriMesh e = s;
  for (Eigen::Index i = 0; i < e.V.rows(); ++i)
    e.V.row(i) = e.V.row(i).cwiseProduct(Eigen::RowVector3d(a, b, c));
  const MassProperties ms = mesh_mass_properties(s), me = mesh_mass_properties(e);
  // The affine map scales the polyhedron's volume by abc exactly.
  EXPECT_NEAR(me.volume / (a * b * c * ms.volume), 1.0, 1e-12);
  const double V = 4.0 / 3.0 * kPi * a * b * c;
  EXPECT_NEAR(me.volume / V, 1.0, 1.5e-3);
  // I_xx = m (b^2 + c^2) / 5 ...
  EXPECT_NEAR(me.inertia(0, 0) / (V * (b * b + c * c) / 5), 1.0, 3e-3);
  EXPECT_NEAR(me.inertia(1, 1) / (V * (a * a + c * c) / 5), 1.0, 3e-3);
  EXPECT_NEAR(me.inertia(2, 2) / (V * (a * a + b * b) / 5), 1.0, 3e-3);
  // Principal axes: the smallest moment is about the long axis x.
  EXPECT_NEAR(std::abs(me.principal_axes.col(0).x()), 1.0, 1e-9);
}

TEST(MassProperties, RefusesEmptyAndInsideOut) {
  EXPECT_THROW(mesh_mass_properties(TriMesh{}), std::invalid_argument);
  TriMesh m = testing::box(1, 1, 1);
  m.F.col(1).swap(m.F.col(2));
  EXPECT_THROW(mesh_mass_properties(m), std::invalid_argument);
  EXPECT_THROW(mesh_mass_properties(testing::box(1, 1, 1), -1.0), std::invalid_argument);
}

TEST(MassProperties, SphericityAndEquivalentDiameter) {
  EXPECT_NEAR(wadell_sphericity(4.0 / 3.0 * kPi, 4 * kPi), 1.0, 1e-12);
  EXPECT_NEAR(wadell_sphericity(1.0, 6.0), 0.8059959770082347, 1e-12);
  EXPECT_NEAR(equal_volume_diameter(kPi / 6), 1.0, 1e-12);
}

}  // namespace
}  // namespace clump

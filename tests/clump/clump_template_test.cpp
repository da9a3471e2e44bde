#include "clump/clump_template.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "test_util.hpp"

namespace clump {
namespace {

TEST(ClumpTemplate, BoxInMillimetresBecomesSiAtItsCentreOfMass) {
  TemplateSource src;
  src.kind = "mesh";
  src.mesh_unit = "mm";
  src.unit_to_m = length_unit_to_m("mm");
  TemplateOptions o;
  o.density = 2000;
  o.fill.n_spheres = 10;
  o.fill.resolution = 24;
  o.metrics.n_mesh_samples = 2000;
  o.metrics.n_clump_samples = 2000;
  o.metrics.resolution = 48;
  const ClumpTemplate t = build_template(testing::box(20, 10, 5), src, o);
  const double V = 20e-3 * 10e-3 * 5e-3;
  EXPECT_NEAR(t.mass.volume / V, 1.0, 1e-12);
  EXPECT_NEAR(t.mass.mass, 2000 * V, 1e-15);
  EXPECT_NEAR(t.mass.inertia(0, 0) / (2000 * V * (1e-4 + 25e-6) / 12), 1.0, 1e-9);
  EXPECT_NEAR((t.source.origin_m - Eigen::Vector3d(10e-3, 5e-3, 2.5e-3)).norm(), 0, 1e-15);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Sphere& s : t.spheres) {
    EXPECT_LT(s.center.cwiseAbs().maxCoeff(), 10e-3);
    EXPECT_LT(s.radius, 2.5e-3 + 2 * 20e-3 / 24);  // inscribed + the refinement's 2 voxels
    c += s.center;
  }
  EXPECT_EQ(t.spheres.size(), 10u);
  EXPECT_TRUE(t.has_metrics);
  EXPECT_GT(t.metrics.iou, 0.6);
  EXPECT_NEAR(t.source.dimensions_m.x(), 20e-3, 1e-12);
}

TEST(ClumpTemplate, ParametricTemplatesAreFastForTheFactory) {
  for (ShapeClass c : {ShapeClass::kCone, ShapeClass::kPrism, ShapeClass::kEllipsoid,
                       ShapeClass::kSheet, ShapeClass::kCylinder}) {
    const auto t0 = std::chrono::steady_clock::now();
    const ClumpTemplate t = make_parametric_template(c, 0.03, 0.02, 0.012, 20);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, 1.0) << to_string(c);
    EXPECT_GE(t.spheres.size(), 10u) << to_string(c);
    EXPECT_LE(t.spheres.size(), 20u) << to_string(c);
    EXPECT_GT(t.fill.grid_iou, 0.75) << to_string(c);
    EXPECT_NEAR(t.mass.volume, t.mass.mass / t.density, 1e-18);
  }
}

TEST(ClumpTemplate, LengthUnits) {
  EXPECT_EQ(length_unit_to_m("mm"), 1e-3);
  EXPECT_EQ(length_unit_to_m("unitless"), 1.0);
  EXPECT_THROW(length_unit_to_m("furlong"), std::invalid_argument);
}

}  // namespace
}  // namespace clump

#include "clump/clump_template.hpp"

#include <gtest/gtest.h>

#include "core/units.hpp"
#include "test_util.hpp"

namespace clump {
namespace {

TEST(ClumpTemplate, BoxInMillimetresBecomesSiAtItsCentreOfMass) {
  TemplateSource src;
  src.kind = "mesh";
  src.mesh_unit = "mm";
  src.unit_to_m = core::length_unit_to_m("mm");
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
  EXPECT_NEAR((to_eigen(t.source.origin_m) - Eigen::Vector3d(10e-3, 5e-3, 2.5e-3)).norm(), 0,
              1e-15);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Sphere& s : t.spheres) {
    EXPECT_LT(s.center.cwiseAbs().maxCoeff(), 10e-3);
    EXPECT_LT(s.radius, 2.5e-3 + 2 * 20e-3 / 24);  // inscribed + the refinement's 2 voxels
    c += s.center;
  }
  EXPECT_EQ(t.spheres.size(), 10u);
  EXPECT_TRUE(t.has_metrics);
  EXPECT_GT(t.metrics.iou, 0.6);
  EXPECT_NEAR(t.source.dimensions_m[0], 20e-3, 1e-12);
}

// The factory's templates: 10-20 spheres filling the class's surface (grid IoU > 0.75) with
// consistent mass properties. Their cost is a benchmark figure (bench_clump_compare prints
// parametric_*_s), not a timed test: under the sanitizers on a loaded machine a template took
// 1.46 s, where the Release build takes ~0.1 s.
TEST(ClumpTemplate, ParametricTemplatesFillTheirClassWithFewSpheres) {
  for (ShapeClass c : {ShapeClass::kCone, ShapeClass::kPrism, ShapeClass::kEllipsoid,
                       ShapeClass::kSheet, ShapeClass::kCylinder}) {
    const ClumpTemplate t = make_parametric_template(c, 0.03, 0.02, 0.012, 20);
    EXPECT_GE(t.spheres.size(), 10u) << to_string(c);
    EXPECT_LE(t.spheres.size(), 20u) << to_string(c);
    EXPECT_GT(t.fill.grid_iou, 0.75) << to_string(c);
    EXPECT_NEAR(t.mass.volume, t.mass.mass / t.density, 1e-18);
  }
}

TEST(ClumpTemplate, RecordKeepsEveryValueOfTheTemplate) {
  const ClumpTemplate t = make_parametric_template(ShapeClass::kPrism, 0.03, 0.02, 0.012, 12);
  const core::ClumpTemplateRecord r = to_record(t);
  ASSERT_EQ(r.spheres.size(), t.spheres.size());
  for (std::size_t k = 0; k < t.spheres.size(); ++k) {
    EXPECT_EQ(to_eigen(r.spheres[k].center), t.spheres[k].center);
    EXPECT_EQ(r.spheres[k].radius, t.spheres[k].radius);
  }
  ASSERT_TRUE(r.mass && r.fill && r.source);
  EXPECT_FALSE(r.metrics);  // the factory's templates are not measured
  EXPECT_EQ(r.mass->density, t.density);
  EXPECT_EQ(to_eigen(r.mass->inertia), t.mass.inertia);
  EXPECT_EQ(r.fill->grid_iou, t.fill.grid_iou);
  EXPECT_EQ(r.source->shape_class, "prism");
}

}  // namespace
}  // namespace clump

#include "clump/sphere_fill.hpp"

#include <gtest/gtest.h>

#include "clump/mesh_io.hpp"
#include "clump/parametric.hpp"
#include "clump/surface_distance.hpp"
#include "test_util.hpp"

namespace clump {
namespace {

TEST(SphereFill, InscribedSpheresLieInsideTheSurface) {
  const TriMesh m = make_parametric_mesh(ShapeClass::kCone, 3.0, 1.5, 1.0);
  FillOptions o;
  o.n_spheres = 20;
  o.refine = false;
  o.resolution = 40;
  const FillResult r = fill_spheres(m, o);
  ASSERT_EQ(r.spheres.size(), 20u);
  const SurfaceDistance sd(m);
  for (const Sphere& s : r.spheres) EXPECT_LE(s.radius, sd.distance(s.center) + 1e-12);
  EXPECT_EQ(r.grid_spill, 0.0);
}

TEST(SphereFill, RefinedSpheresProtrudeAtMostMaxProtrusion) {
  const TriMesh m = make_parametric_mesh(ShapeClass::kPrism, 3.0, 2.0, 1.5);
  FillOptions o;
  o.n_spheres = 20;
  o.resolution = 40;
  const FillResult r = fill_spheres(m, o);
  const double h = 3.0 / 40;
  const SurfaceDistance sd(m);
  for (const Sphere& s : r.spheres)
    EXPECT_LE(s.radius, sd.distance(s.center) + o.max_protrusion * h + 1e-12);
  EXPECT_LE(r.grid_spill, o.max_spill + 1e-12);
  double rmax = 0, rmin = 1e9;
  for (const Sphere& s : r.spheres)
    rmax = std::max(rmax, s.radius), rmin = std::min(rmin, s.radius);
  EXPECT_GE(rmin, o.min_radius_ratio * rmax * (1 - 1e-9));
}

TEST(SphereFill, ASphereMeshYieldsOneSphere) {
  const TriMesh s = make_icosphere(3);
  FillOptions o;
  o.n_spheres = 50;
  o.target_iou = 0.95;
  o.resolution = 32;
  const FillResult r = fill_spheres(s, o);
  ASSERT_EQ(r.spheres.size(), 1u);
  EXPECT_NEAR(r.spheres[0].center.norm(), 0, 0.1);
  EXPECT_NEAR(r.spheres[0].radius, 1.0, 0.05);
}

TEST(SphereFill, CoverageGrowsWithTheSphereCount) {
  const TriMesh m = make_parametric_mesh(ShapeClass::kSheet, 3.0, 2.0, 0.8);
  double prev = 0;
  for (int n : {2, 8, 32}) {
    FillOptions o;
    o.n_spheres = n;
    o.resolution = 40;
    const FillResult r = fill_spheres(m, o);
    EXPECT_GT(r.grid_iou, prev) << n;
    prev = r.grid_iou;
  }
  EXPECT_GT(prev, 0.85);
}

TEST(SphereFill, RejectsBadOptions) {
  FillOptions o;
  o.n_spheres = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.min_radius_ratio = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o = {};
  o.resolution = 4;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

}  // namespace
}  // namespace clump

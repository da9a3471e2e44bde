#include "clump/metrics.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "clump/parametric.hpp"
#include "test_util.hpp"

namespace clump {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Metrics, ConcentricSphereInAFineIcosphere) {
  // Clump: one sphere r = 0.9 inside the unit (icosphere) sphere: every figure has a closed
  // form: V ratio = IoU = 0.729, no spill, Hausdorff = 0.1 / d_eq.
  const TriMesh s = make_icosphere(5);
  MetricsOptions o;
  o.n_mesh_samples = 5000;
  o.n_clump_samples = 5000;
  o.resolution = 100;
  const ClumpMetrics m = clump_metrics(s, {{Eigen::Vector3d::Zero(), 0.9}}, o);
  const double vs = 4.0 / 3.0 * kPi;
  EXPECT_NEAR(m.volume_ratio, 0.729, 0.01);
  EXPECT_NEAR(m.iou, 0.729, 0.01);
  EXPECT_NEAR(m.spill, 0.0, 1e-9);
  EXPECT_NEAR(m.uncovered, 0.271, 0.01);
  EXPECT_NEAR(m.d_eq, 2.0, 0.01);
  EXPECT_NEAR(m.hausdorff * m.d_eq, 0.1, 0.002);
  EXPECT_NEAR(m.mean_dev_mesh_to_clump * m.d_eq, 0.1, 0.002);
  // Same density: I = 2/5 m r^2 scales with r^5; mass-matched with r^2.
  EXPECT_NEAR(m.inertia_error_same_density, 1 - std::pow(0.9, 5), 0.02);
  EXPECT_NEAR(m.inertia_error_mass_matched, 1 - 0.81, 0.02);
  EXPECT_NEAR(m.sphericity_clump, 1.0, 0.02);
  EXPECT_LT(m.voxel_error, 0.02);
  (void)vs;
}

TEST(Metrics, SpillOfASphereSpanningTheBox) {
  // A unit box and a sphere of radius 0.5 at its centre: inscribed; shift it by 0.25 along x:
  // the cap beyond x = 1 is spill, with volume pi h^2 (3r - h) / 3, h = 0.25.
  const TriMesh b = testing::box(1, 1, 1);
  MetricsOptions o;
  o.n_mesh_samples = 2000;
  o.n_clump_samples = 2000;
  const ClumpMetrics m = clump_metrics(b, {{Eigen::Vector3d(0.75, 0.5, 0.5), 0.5}}, o);
  const double cap = kPi * 0.25 * 0.25 * (1.5 - 0.25) / 3;
  EXPECT_NEAR(m.spill, cap, 0.003);
  EXPECT_NEAR(m.volume_ratio, kPi / 6, 0.003);
  // Centred, the sphere touches all faces: the farthest exposed point is along a diagonal,
  // 0.5 - 0.5 / sqrt(3) from the faces; the corners are sqrt(3) / 2 - 0.5 from the sphere.
  const ClumpMetrics c = clump_metrics(b, {{Eigen::Vector3d(0.5, 0.5, 0.5), 0.5}}, o);
  EXPECT_NEAR(c.max_dev_clump_to_mesh * c.d_eq, 0.5 - 0.5 / std::sqrt(3.0), 0.01);
  EXPECT_NEAR(c.max_dev_mesh_to_clump * c.d_eq, std::sqrt(3.0) / 2 - 0.5, 0.03);
  EXPECT_LE(c.max_dev_mesh_to_clump * c.d_eq, std::sqrt(3.0) / 2 - 0.5 + 1e-12);
}

TEST(Metrics, RefusesAnEmptyClump) {
  EXPECT_THROW(clump_metrics(testing::box(1, 1, 1), {}), std::invalid_argument);
}

}  // namespace
}  // namespace clump

#include "pipelines/repose/heap_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace pipelines {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Sphere tops on the cone z = h - r tan(angle) (radius 0: the top is the centre), densely
/// in r and azimuth, plus spheres buried below it that never make the surface.
struct Cone {
  std::vector<dem::Vec3> centres;
  std::vector<double> radii;
};
Cone cone(double angle_deg, double h, double r_max, int n, std::uint64_t seed,
          double angle_other_half_deg = -1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Cone c;
  for (int k = 0; k < n; ++k) {
    const double r = r_max * std::sqrt(u(rng)), phi = 2 * std::numbers::pi * u(rng);
    const double a =
        (angle_other_half_deg > 0 && std::cos(phi) < 0) ? angle_other_half_deg : angle_deg;
    const double z = h - r * std::tan(a * kDeg);
    if (z < 0) continue;
    c.centres.push_back({r * std::cos(phi), r * std::sin(phi), z});
    c.radii.push_back(0);
    c.centres.push_back({r * std::cos(phi), r * std::sin(phi), z * u(rng) - 1e-3});  // buried
    c.radii.push_back(0);
  }
  return c;
}

TEST(HeapProfile, PointsOnAConeGiveItsAngleInEverySector) {
  for (double angle : {20.0, 33.0, 45.0}) {
    const double h = 0.05, r_max = h / std::tan(angle * kDeg);
    const Cone c = cone(angle, h, r_max, 20000, 7);
    const auto profiles = surface_profiles(c.centres, c.radii, {0, 0, 0}, 8, r_max / 20);
    ASSERT_EQ(profiles.size(), 8u);
    for (const SectorProfile& p : profiles) {
      const auto fit = fit_flank(p.points, 0.2 * h, 0.8 * h);
      ASSERT_TRUE(fit.has_value());
      EXPECT_NEAR(fit->angle / kDeg, angle, 1e-9) << angle;
      EXPECT_NEAR(fit->intercept, h, 1e-12);
      EXPECT_LT(fit->rms_residual, 1e-12);
      EXPECT_GE(fit->n_points, 10);
      const auto foot = foot_radius(*fit, 0.0);
      ASSERT_TRUE(foot.has_value());
      EXPECT_NEAR(*foot, r_max, 1e-9);
    }
  }
}

TEST(HeapProfile, TwoSidesOfAnAsymmetricHeapKeepTheirAngles) {
  // 30 deg where x > 0, 40 deg where x < 0; 4 sectors: [0, 90) and [270, 360) are x > 0.
  const Cone c = cone(30, 0.04, 0.04 / std::tan(30 * kDeg), 20000, 11, 40);
  const auto profiles = surface_profiles(c.centres, c.radii, {0, 0, 0}, 4, 0.002);
  std::vector<double> angles;
  for (const SectorProfile& p : profiles) {
    const auto fit = fit_flank(p.points, 0.2 * 0.04, 0.8 * 0.04);
    ASSERT_TRUE(fit.has_value());
    angles.push_back(fit->angle / kDeg);
  }
  // Sectors [90, 180) and [180, 270) lie in x < 0.
  EXPECT_NEAR(angles[0], 30, 1e-9);
  EXPECT_NEAR(angles[1], 40, 1e-9);
  EXPECT_NEAR(angles[2], 40, 1e-9);
  EXPECT_NEAR(angles[3], 30, 1e-9);
  const MeanStd m = mean_std(angles);
  EXPECT_NEAR(m.mean, 35, 1e-9);
  EXPECT_NEAR(m.std, std::sqrt(4 * 25.0 / 3), 1e-9);  // sample std of 30, 40, 40, 30
  EXPECT_EQ(m.n, 4);
}

TEST(HeapProfile, OnlyTheFlankBandIsFitted) {
  // A cone of 30 deg between 20 % and 80 % of its height, a flat cap above and a flat toe
  // below: the band fit sees only the cone.
  std::vector<ProfilePoint> p;
  const double h = 0.05, t = std::tan(30 * kDeg);
  for (int k = 0; k <= 100; ++k) {
    const double r = k * 0.001;
    p.push_back({r, std::clamp(h - r * t, 0.1 * h, 0.9 * h)});
  }
  const auto fit = fit_flank(p, 0.2 * h, 0.8 * h);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->angle / kDeg, 30, 1e-9);
}

TEST(HeapProfile, StragglersBeyondAGapAreNotPartOfTheHeap) {
  const double h = 0.03, r_max = h / std::tan(35 * kDeg);
  Cone c = cone(35, h, r_max, 20000, 5);
  // A particle that rolled far away, standing high enough to be in the band.
  c.centres.push_back({3 * r_max, 0.001, 0.5 * h});
  c.radii.push_back(0);
  const auto profiles = surface_profiles(c.centres, c.radii, {0, 0, 0}, 8, r_max / 15);
  for (const ProfilePoint& q : profiles[0].points) EXPECT_LE(q.r, 1.01 * r_max);
  const auto fit = fit_flank(profiles[0].points, 0.2 * h, 0.8 * h);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->angle / kDeg, 35, 1e-9);
}

TEST(HeapProfile, TheProfileKeepsTheHighestTopOfEachBin) {
  // Two spheres in one bin: the higher top (centre z + radius) is the surface.
  const std::vector<dem::Vec3> c{{0.010, 0, 0.010}, {0.011, 0, 0.005}};
  const std::vector<double> r{0.001, 0.008};
  const auto p = surface_profiles(c, r, {0, 0, 0}, 2, 0.005);
  ASSERT_EQ(p[0].points.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].points[0].r, 0.011);
  EXPECT_DOUBLE_EQ(p[0].points[0].z, 0.013);
  EXPECT_TRUE(p[1].points.empty());
}

TEST(HeapProfile, TooFewPointsGiveNoFitAndBadArgumentsAreRefused) {
  EXPECT_FALSE(fit_flank({{0.01, 0.02}, {0.02, 0.01}}, 0, 1).has_value());
  // Points rising outward (stragglers on a low crest) are no flank: no fit, not a negative
  // angle.
  EXPECT_FALSE(fit_flank({{0.01, 0.010}, {0.02, 0.012}, {0.03, 0.015}}, 0, 1).has_value());
  EXPECT_FALSE(fit_flank({{0.01, 0.010}, {0.02, 0.010}, {0.03, 0.010}}, 0, 1).has_value());
  EXPECT_FALSE(fit_flank({{0.01, 0.02}, {0.01, 0.01}, {0.01, 0.015}}, 0, 1).has_value());
  EXPECT_THROW(surface_profiles({{0, 0, 0}}, {}, {0, 0, 0}, 4, 0.01), std::invalid_argument);
  EXPECT_THROW(surface_profiles({{0, 0, 0}}, {0.1}, {0, 0, 0}, 0, 0.01), std::invalid_argument);
  EXPECT_THROW(surface_profiles({{0, 0, 0}}, {0.1}, {0, 0, 0}, 4, 0), std::invalid_argument);
}

TEST(HeapProfile, MeanStdOfOneValueHasNoSpread) {
  const MeanStd m = mean_std({31.5});
  EXPECT_DOUBLE_EQ(m.mean, 31.5);
  EXPECT_DOUBLE_EQ(m.std, 0);
  EXPECT_EQ(mean_std({}).n, 0);
}

}  // namespace
}  // namespace pipelines

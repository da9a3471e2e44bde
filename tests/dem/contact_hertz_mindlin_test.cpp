#include "dem/contact_hertz_mindlin.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dem/rolling_friction.hpp"
#include "dem/time_step.hpp"

namespace dem {
namespace {

PairParams params(double e = 0.5, double mu = 0.4) {
  return make_pair_params(7.7809e9, 1.7410e9, e, mu, 0.0);
}

TEST(HertzMindlin, ElasticNormalForceAtKnownOverlap) {
  // F = 4/3 E* sqrt(R*) d^1.5 with R* = 1 mm, d = 1 um: 4/3 * 7.7809e9 * sqrt(1e-3) * 1e-9.
  EXPECT_NEAR(hertz_normal_force(1e-6, 1e-3, 7.7809e9),
              4.0 / 3.0 * 7.7809e9 * std::sqrt(1e-3) * 1e-9, 1e-9);
  EXPECT_DOUBLE_EQ(hertz_normal_force(0.0, 1e-3, 7.7809e9), 0.0);
}

TEST(HertzMindlin, StaticContactWithoutMotionIsPurelyElastic) {
  Vec3 spring{};
  const ContactKinematics k{{0, 0, 1}, 2e-6, {0, 0, 0}, 1e-3, 1e-3};
  const ContactForce f = hertz_mindlin(k, params(), 1e-6, spring);
  EXPECT_NEAR(f.force.z, hertz_normal_force(2e-6, 1e-3, 7.7809e9), 1e-9);
  EXPECT_DOUBLE_EQ(f.force.x, 0.0);
  EXPECT_FALSE(f.sliding);
}

TEST(HertzMindlin, DampingOpposesApproach) {
  Vec3 spring{};
  const ContactKinematics approaching{{0, 0, 1}, 2e-6, {0, 0, -0.5}, 1e-3, 1e-3};
  const ContactKinematics separating{{0, 0, 1}, 2e-6, {0, 0, 0.5}, 1e-3, 1e-3};
  const double elastic = hertz_normal_force(2e-6, 1e-3, 7.7809e9);
  EXPECT_GT(hertz_mindlin(approaching, params(), 1e-6, spring).normal_force, elastic);
  spring = {};
  EXPECT_LT(hertz_mindlin(separating, params(), 1e-6, spring).normal_force, elastic);
}

TEST(HertzMindlin, TangentialSpringIsIncrementalWithStiffnessEightGStarA) {
  Vec3 spring{};
  const double d = 2e-6, r = 1e-3, dt = 1e-7;
  const ContactKinematics k{{0, 0, 1}, d, {0.01, 0, 0}, r, 1e-3};
  PairParams p = params(1.0, 10.0);  // elastic, no Coulomb limit in reach
  const ContactForce f = hertz_mindlin(k, p, dt, spring);
  EXPECT_NEAR(spring.x, 0.01 * dt, 1e-20);
  EXPECT_NEAR(f.force.x, -8.0 * p.g_star * std::sqrt(r * d) * spring.x, 1e-12);
}

TEST(HertzMindlin, TangentialDampingUsesTheTangentialStiffness) {
  // F_t = -S_t xi - 2 sqrt(5/6) beta sqrt(S_t m*) v_t with a fresh spring (xi = v_t dt).
  Vec3 spring{};
  const double d = 2e-6, r = 1e-3, m = 1e-3, dt = 1e-8, vt = 1e-3;
  const PairParams p = params(0.5, 10.0);
  const ContactKinematics k{{0, 0, 1}, d, {vt, 0, 0}, r, m};
  const ContactForce f = hertz_mindlin(k, p, dt, spring);
  const double s_t = 8.0 * p.g_star * std::sqrt(r * d);
  const double expected = -s_t * vt * dt + kTwoSqrtFiveSixths * p.beta * std::sqrt(s_t * m) * vt;
  EXPECT_NEAR(f.force.x / expected, 1.0, 1e-12);
}

TEST(HertzMindlin, CoulombCapHoldsAndTheSpringStaysOnTheLimit) {
  Vec3 spring{1e-5, 0, 0};  // far beyond the limit
  const ContactKinematics k{{0, 0, 1}, 2e-6, {0.2, 0.1, -0.1}, 1e-3, 1e-3};
  const PairParams p = params(0.3, 0.44);
  const ContactForce f = hertz_mindlin(k, p, 1e-6, spring);
  const Vec3 ft = f.force - f.normal_force * Vec3{0, 0, 1};
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(norm(ft), 0.44 * f.normal_force, 1e-9 * f.normal_force);
  const double s_t = 8.0 * p.g_star * std::sqrt(1e-3 * 2e-6);
  EXPECT_NEAR(s_t * norm(spring), 0.44 * f.normal_force, 1e-9 * f.normal_force);
}

TEST(HertzMindlin, SpringIsRotatedIntoTheNewTangentPlaneKeepingItsLength) {
  Vec3 spring{1e-8, 0, 0};
  const Vec3 tilted{std::sin(0.1), 0, std::cos(0.1)};
  const ContactKinematics k{tilted, 2e-6, {0, 0, 0}, 1e-3, 1e-3};
  hertz_mindlin(k, params(1.0, 10.0), 1e-6, spring);
  EXPECT_NEAR(dot(spring, tilted), 0.0, 1e-22);
  EXPECT_NEAR(norm(spring), 1e-8, 1e-20);
}

TEST(RollingFriction, ConstantTorqueOpposesOwnSpin) {
  const Vec3 t = rolling_torque_cdt(0.05, 10.0, 2e-3, {0, 3.0, 0});
  EXPECT_NEAR(t.y, -0.05 * 10.0 * 2e-3, 1e-15);
  EXPECT_DOUBLE_EQ(t.x, 0.0);
  EXPECT_DOUBLE_EQ(norm(rolling_torque_cdt(0.05, 10.0, 2e-3, {0, 0, 0})), 0.0);
  EXPECT_DOUBLE_EQ(norm(rolling_torque_cdt(0.05, -1.0, 2e-3, {1, 0, 0})), 0.0);
}

TEST(RayleighTime, MatchesTheBenchmarkFigureForTheSmallestSphere) {
  // BENCHMARK.md: 2 mm gangue sphere, Rayleigh time 4.53 us.
  const double g = 15e9 / (2 * 1.19);
  EXPECT_NEAR(rayleigh_time(2e-3, 2700.0, g, 0.19), 4.53e-6, 0.01e-6);
}

}  // namespace
}  // namespace dem

// Rigid multi-sphere clumps: rotation with full inertia, contact summation to the body,
// resting geometry and energy conservation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/contact_hertz_mindlin.hpp"
#include "dem/system.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

using testing::floor_plane;
using testing::study_materials;

Settings quiet(double dt = 0.0) {
  Settings s;
  s.gravity = {0, 0, 0};
  s.dt = dt;
  return s;
}

Vec3 angular_momentum(const System& sys, int b) {
  const Quat q = sys.body_orientation()[b];
  const Vec3 wb = rotate_inverse(q, sys.body_angular_velocity()[b]);
  return rotate(q, hadamard(sys.body_inertia()[b], wb));
}

double rotational_energy(const System& sys, int b) {
  const Vec3 wb = rotate_inverse(sys.body_orientation()[b], sys.body_angular_velocity()[b]);
  return 0.5 * dot(wb, hadamard(sys.body_inertia()[b], wb));
}

BodyTemplate asymmetric_template() {
  BodyTemplate t;
  t.name = "asym";
  t.centers = {{0, 0, 0}, {3e-3, 0, 0}, {0, 1.5e-3, 0}, {-1e-3, 0.5e-3, 0.8e-3}};
  t.radii = {2e-3, 1.5e-3, 1.2e-3, 1.0e-3};
  return t;
}

TEST(Clump, FreeAsymmetricBodyKeepsAngularMomentumAndEnergy) {
  System sys(quiet(2e-6), study_materials());
  const int t = sys.add_template(asymmetric_template());
  // Spin mostly about an axis that is not principal, so the body tumbles.
  sys.add_clump(t, 0, {{0, 0, 0}, quat_from_rotation_vector({0.3, -0.2, 0.7}), {}, {20, 35, -12}});
  sys.initialize();
  const Vec3 l0 = angular_momentum(sys, 0);
  const double e0 = rotational_energy(sys, 0);
  const Vec3 inertia = sys.body_inertia()[0];
  EXPECT_LT(inertia.x, inertia.y);
  EXPECT_LT(inertia.y, inertia.z);
  // 0.5 s at ~40 rad/s: about three full rotations, 250k steps.
  double worst_l = 0, worst_e = 0;
  for (int k = 0; k < 10; ++k) {
    sys.step(25000);
    worst_l = std::max(worst_l, norm(angular_momentum(sys, 0) - l0) / norm(l0));
    worst_e = std::max(worst_e, std::abs(rotational_energy(sys, 0) - e0) / e0);
  }
  EXPECT_LT(worst_l, 1e-3);
  EXPECT_LT(worst_e, 1e-3);
  // The orientation changed a lot (it really rotated).
  EXPECT_LT(std::abs(sys.body_orientation()[0].w), 0.999);
}

TEST(Clump, MassAndInertiaComeFromTheSphereUnionNotTheSum) {
  System sys(quiet(), study_materials());
  BodyTemplate t;
  t.centers = {{-1e-3, 0, 0}, {1e-3, 0, 0}};
  t.radii = {2e-3, 2e-3};
  const int ti = sys.add_template(t);
  sys.add_clump(ti, 0, {{0, 0, 0.01}, {}, {}, {}});
  const double r = 2e-3, d = 2e-3;
  const double lens = std::numbers::pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
  const double union_volume = 2 * 4.0 / 3.0 * std::numbers::pi * r * r * r - lens;
  EXPECT_NEAR(sys.body_mass()[0] / (2700.0 * union_volume), 1.0, 3e-4);
}

TEST(Clump, SpheresOfOneBodyNeverTouchEachOther) {
  System sys(quiet(), study_materials());
  const int t = sys.add_template(asymmetric_template());  // its spheres overlap heavily
  sys.add_clump(t, 0, {{0, 0, 0.01}, {}, {}, {}});
  sys.initialize();
  sys.step(1000);
  EXPECT_EQ(sys.n_pair_contacts(), 0);
  EXPECT_DOUBLE_EQ(norm(sys.body_velocity()[0]), 0.0);
}

// Two-sphere clump: spheres of radius r, centres 2a apart.
constexpr double kR = 3e-3, kA = 2.5e-3;

BodyTemplate dumbbell() {
  BodyTemplate t;
  t.name = "dumbbell";
  t.centers = {{-kA, 0, 0}, {kA, 0, 0}};
  t.radii = {kR, kR};
  return t;
}

struct Rest {
  Vec3 com;
  Vec3 wall_force;
  double mass;
};

Rest drop(const Quat& orientation, double height) {
  Settings s;
  s.dt_fraction = 0.15;
  System sys(s, study_materials());
  sys.add_wall(floor_plane());
  const int t = sys.add_template(dumbbell());
  sys.add_clump(t, 0, {{0, 0, height}, orientation, {}, {}});
  sys.initialize();
  sys.step(static_cast<int>(0.15 / sys.dt()));
  return {sys.body_position()[0], sys.wall_force(0), sys.body_mass()[0]};
}

TEST(Clump, TwoSphereClumpDroppedFlatRestsOnBothSpheres) {
  const Rest r = drop({}, 0.01);
  // Both spheres on the floor: the centre of mass is one radius up, less the static overlap
  // of half the weight on each sphere.
  MaterialTable m = study_materials();
  m.mix();
  const double overlap = hertz_static_overlap(0.5 * r.mass * 9.81, kR, m.pair(0, 1).e_star);
  EXPECT_NEAR(r.com.z, kR - overlap, 0.01 * overlap + 1e-8);
  EXPECT_NEAR(r.wall_force.z / (-r.mass * 9.81), 1.0, 1e-3);
}

TEST(Clump, TwoSphereClumpDroppedOnEndStandsOnOneSphere) {
  // Axis vertical: a rotation of 90 degrees about y.
  const Quat upright = quat_from_rotation_vector({0, std::numbers::pi / 2, 0});
  const Rest r = drop(upright, 0.015);
  MaterialTable m = study_materials();
  m.mix();
  const double overlap = hertz_static_overlap(r.mass * 9.81, kR, m.pair(0, 1).e_star);
  EXPECT_NEAR(r.com.z, kR + kA - overlap, 0.01 * overlap + 1e-8);
  EXPECT_NEAR(r.wall_force.z / (-r.mass * 9.81), 1.0, 1e-3);
}

TEST(Clump, TumblingClumpOnAPlaneConservesEnergyWhenElasticAndFrictionless) {
  Settings s;
  s.dt_fraction = 0.1;
  System sys(s, study_materials(1.0, 0.0, 0.0, 1.0, 0.0, 0.0));
  sys.add_wall(floor_plane());
  const int t = sys.add_template(asymmetric_template());
  sys.add_clump(
      t, 0,
      {{0, 0, 0.006}, quat_from_rotation_vector({0.4, 0.1, -0.3}), {0.05, 0, -0.1}, {30, -50, 10}});
  sys.initialize();
  const double e0 = sys.energy().total();
  double worst = 0;
  int bounces = 0;
  double vz_before = sys.body_velocity()[0].z;
  for (int k = 0; k < 4000; ++k) {
    sys.step(100);
    const double vz = sys.body_velocity()[0].z;
    if (vz_before < 0 && vz > 0) ++bounces;  // came back up from the floor
    vz_before = vz;
    worst = std::max(worst, std::abs(sys.energy().total() - e0) / e0);
  }
  EXPECT_GE(bounces, 2);
  EXPECT_LT(worst, 1e-3);
}

TEST(Clump, TemplateErrorsNameTheTemplate) {
  System sys(quiet(), study_materials());
  BodyTemplate t;
  t.name = "rock_07";
  t.centers = {{0, 0, 0}};
  t.radii = {-0.002};
  try {
    sys.add_template(t);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rock_07"), std::string::npos);
  }
}

}  // namespace
}  // namespace dem

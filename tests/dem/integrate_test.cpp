// The integrator alone: velocity Verlet is exact for a constant force, a free symmetric top
// keeps its spin, spheres follow their body, walls drift with their velocity.
#include "dem/integrate.hpp"

#include <gtest/gtest.h>

namespace dem {
namespace {

BodyArrays one_body(double m, const Vec3& inertia, int tmpl) {
  BodyArrays b;
  b.position = {{0, 0, 0}};
  b.velocity = {{1.0, 0, 0}};
  b.angular_velocity = {{0, 0, 0}};
  b.angular_momentum = {{0, 0, 0}};
  b.force = {{0, 0, -m * 9.81}};
  b.torque = {{0, 0, 0}};
  b.orientation = {Quat{}};
  b.mass = {m};
  b.inv_mass = {1 / m};
  b.inertia = {inertia};
  b.inv_inertia = {{1 / inertia.x, 1 / inertia.y, 1 / inertia.z}};
  b.first_sphere = {0};
  b.n_spheres = {tmpl < 0 ? 1 : 2};
  b.template_index = {tmpl};
  b.fixed = {0};
  return b;
}

SphereArrays spheres_of(int n) {
  SphereArrays s;
  s.position.assign(n, Vec3{});
  s.offset = n == 1 ? std::vector<Vec3>{{0, 0, 0}} : std::vector<Vec3>{{-1e-3, 0, 0}, {1e-3, 0, 0}};
  s.radius.assign(n, 1e-3);
  s.body.assign(n, 0);
  s.material.assign(n, 0);
  s.single.assign(n, n == 1);
  return s;
}

TEST(Integrate, ConstantForceGivesTheExactParabola) {
  BodyArrays b = one_body(0.01, {1e-8, 1e-8, 1e-8}, -1);
  SphereArrays s = spheres_of(1);
  const double dt = 1e-4;
  const int n = 1000;
  for (int k = 0; k < n; ++k) {
    kick_drift(b, s, dt, {});
    half_kick(b, dt);  // the force is constant: no re-evaluation needed
  }
  const double t = n * dt;
  EXPECT_NEAR(b.position[0].x, t, 1e-12);
  EXPECT_NEAR(b.position[0].z, -0.5 * 9.81 * t * t, 1e-12);
  EXPECT_NEAR(b.velocity[0].z, -9.81 * t, 1e-12);
  EXPECT_EQ(s.position[0].z, b.position[0].z);  // the sphere follows its body
}

TEST(Integrate, ClumpSpinningAboutAPrincipalAxisKeepsItsRateAndMovesItsSpheres) {
  BodyArrays b = one_body(0.01, {1e-8, 2e-8, 3e-8}, 0);
  b.force = {{0, 0, 0}};
  b.velocity = {{0, 0, 0}};
  const double w = 10.0;  // [rad/s] about z, a principal axis
  b.angular_velocity = {{0, 0, w}};
  b.angular_momentum = {{0, 0, 3e-8 * w}};
  SphereArrays s = spheres_of(2);
  place_spheres(b, s, {});
  const std::vector<Vec3> start = s.position;
  const double dt = 1e-4;
  const int n = 1571;  // a quarter turn: w n dt = pi/2 (to 1e-4)
  double max_d2 = 0;
  for (int k = 0; k < n; ++k) {
    max_d2 = kick_drift(b, s, dt, start);
    half_kick(b, dt);
  }
  EXPECT_NEAR(b.angular_velocity[0].z, w, 1e-12);
  // Sphere 1 started at +x: now near +y, 1 mm from the centre.
  EXPECT_NEAR(s.position[1].x, 1e-3 * std::cos(w * n * dt), 1e-9);
  EXPECT_NEAR(s.position[1].y, 1e-3 * std::sin(w * n * dt), 1e-9);
  EXPECT_NEAR(max_d2, norm2(s.position[1] - start[1]), 1e-18);
}

// 300 rad/s at dt = 1e-4 s turns 0.03 rad a step, past the batch's series: kick_drift takes
// the scalar reference for it, and the result is the same exact spin.
TEST(Integrate, AClumpTurningFasterThanTheSeriesTakesTheScalarPath) {
  BodyArrays b = one_body(0.01, {1e-8, 2e-8, 3e-8}, 0);
  b.force = {{0, 0, 0}};
  b.velocity = {{0, 0, 0}};
  const double w = 300.0, dt = 1e-4;
  ASSERT_GT(w * dt * w * dt, kSmallRotationAngle2);
  b.angular_velocity = {{0, 0, w}};
  b.angular_momentum = {{0, 0, 3e-8 * w}};
  SphereArrays s = spheres_of(2);
  place_spheres(b, s, {});
  const int n = 100;
  for (int k = 0; k < n; ++k) {
    kick_drift(b, s, dt, {});
    half_kick(b, dt);
  }
  EXPECT_NEAR(b.angular_velocity[0].z, w, 1e-9);
  EXPECT_NEAR(s.position[1].x, 1e-3 * std::cos(w * n * dt), 1e-12);
  EXPECT_NEAR(s.position[1].y, 1e-3 * std::sin(w * n * dt), 1e-12);
}

TEST(Integrate, WallsDriftWithTheirVelocity) {
  Wall platen;
  platen.point = {0, 0, 0.05};
  platen.velocity = {0, 0, -0.1};
  std::vector<Wall> walls{platen};
  for (int k = 0; k < 100; ++k) drift_walls(walls, 1e-3);
  EXPECT_NEAR(walls[0].point.z, 0.04, 1e-15);
}

}  // namespace
}  // namespace dem

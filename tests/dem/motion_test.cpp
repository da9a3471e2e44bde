// Fixed particles and moving cylinders: a fixed sphere carries a resting one at the static
// Hertz overlap without moving; a cylinder translated along its axis carries a sphere
// pressed against it by friction at its own speed.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact_hertz_mindlin.hpp"
#include "dem/system.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

constexpr double kR = 2e-3;

TEST(FixedParticle, CarriesARestingSphereAtTheStaticHertzOverlapWithoutMoving) {
  Settings s;
  System sys(s, testing::study_materials());
  const Vec3 base{0.001, -0.002, 0.01};
  const int fixed = sys.add_sphere(kR, 0, {base, {}, {0, 0, 0.3}, {1, 2, 3}});
  sys.add_sphere(kR, 0, {base + Vec3{0, 0, 2 * kR + 1e-5}, {}, {}, {}});
  sys.fix_body(fixed);
  sys.initialize();
  sys.step(60000);
  EXPECT_TRUE(sys.body_fixed(fixed));
  EXPECT_EQ(sys.body_position()[fixed].x, base.x);  // bitwise where it was put
  EXPECT_EQ(sys.body_position()[fixed].z, base.z);
  EXPECT_EQ(norm(sys.body_velocity()[fixed]), 0.0);
  const double m = sys.body_mass()[1], e_star = sys.materials().pair(0, 0).e_star;
  const double delta = hertz_static_overlap(m * 9.81, kR / 2, e_star);
  const double gap = 2 * kR - (sys.body_position()[1].z - base.z);
  EXPECT_NEAR(gap, delta, 2e-3 * delta);
  EXPECT_NEAR(std::abs(sys.body_velocity()[1].z), 0.0, 1e-5);
  // Against a fixed body the contact's effective mass is the moving body's (as on a wall).
  EXPECT_EQ(sys.stiffest_contact().effective_mass, m);
}

TEST(MovingCylinder, RollsASpherePressedAgainstItAtTwoSeventhsOfItsSpeed) {
  // Gravity along +x presses the sphere onto the inner face; the drum moves along its axis
  // at v. Friction at the contact is the only force along the axis, so the angular momentum
  // about the contact line is conserved: once it sticks, the sphere rolls up with its centre
  // at 2/7 v and its surface spinning at 5/7 v (no rolling friction here).
  Settings s;
  s.gravity = {9.81, 0, 0};
  System sys(s, testing::study_materials(0.16, 0.44, 0.0, 0.23, 0.27, 0.0));
  Wall drum;
  drum.name = "drum";
  drum.kind = WallKind::kCylinder;
  drum.material = 1;
  drum.radius = 0.02;
  drum.length = 0.1;
  const double v = 0.01;
  drum.velocity = {0, 0, v};
  sys.add_wall(drum);
  sys.add_sphere(kR, 0, {{0.02 - kR, 0, 0.05}, {}, {0, 0, 0}, {}});
  sys.initialize();
  sys.step(100000);
  EXPECT_NEAR(sys.walls()[0].point.z, v * sys.time(), 1e-12);
  EXPECT_NEAR(sys.body_velocity()[0].z, 2.0 / 7.0 * v, 0.01 * v);
  EXPECT_NEAR(-sys.body_angular_velocity()[0].y * kR, 5.0 / 7.0 * v, 0.01 * v);
}

TEST(MovingCylinder, LiftedPastASphereLeavesItUntouched) {
  // A drum lifted off the floor: once its lower end passes the sphere, no wall force.
  Settings s;
  System sys(s, testing::study_materials());
  sys.add_wall(testing::floor_plane());
  Wall drum;
  drum.name = "drum";
  drum.kind = WallKind::kCylinder;
  drum.material = 1;
  drum.radius = 0.01;
  drum.length = 0.05;
  drum.velocity = {0, 0, 0.5};
  sys.add_wall(drum);
  sys.add_sphere(kR, 0, {{0.00805, 0, kR}, {}, {}, {}});  // overlaps the drum face 0.05 mm
  sys.initialize();
  EXPECT_GT(std::abs(sys.wall_force(1).x), 0.0);  // pushed inwards while the drum is there
  while (sys.walls()[1].point.z < 2 * kR + 0.001) sys.step(100);
  sys.step(10);
  EXPECT_EQ(norm(sys.wall_force(1)), 0.0);
}

TEST(MovingCylinder, FollowsItsVelocityProgramAndStopsAfterIt) {
  // Lifted at 0.1 m/s for 10 ms, held for 5 ms, lowered at 0.05 m/s for 10 ms, then still.
  Settings s;
  System sys(s, testing::study_materials());
  sys.add_wall(testing::floor_plane());
  Wall drum;
  drum.name = "drum";
  drum.kind = WallKind::kCylinder;
  drum.material = 1;
  drum.radius = 0.01;
  drum.length = 0.05;
  drum.program = {{0.010, {0, 0, 0.1}}, {0.015, {}}, {0.025, {0, 0, -0.05}}};
  const int w = sys.add_wall(drum);
  sys.add_sphere(kR, 0, {{0, 0, kR}, {}, {}, {}});
  sys.initialize();
  const double dt = sys.dt();
  auto run_to = [&](double t) { sys.step(static_cast<int>(std::ceil((t - sys.time()) / dt))); };
  run_to(0.005);
  EXPECT_EQ(sys.walls()[w].velocity.z, 0.1);
  run_to(0.012);
  EXPECT_EQ(sys.walls()[w].velocity.z, 0.0);
  run_to(0.03);
  EXPECT_EQ(sys.walls()[w].velocity.z, 0.0);
  // Net travel 0.1 x 0.010 - 0.05 x 0.010 = 0.5 mm, to one step of each segment's speed.
  EXPECT_NEAR(sys.walls()[w].point.z, 0.0005, 0.15 * dt + 1e-12);
  Wall bad = drum;
  bad.program = {{0.02, {}}, {0.01, {}}};
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

TEST(WallMass, ContactDampingUsesTheWallsEffectiveMass) {
  // A sphere bouncing on a plane: with an infinite wall mass the input restitution comes
  // back; with M = m the damping uses m* = m / 2, about 0.7 of the coefficient, and the
  // rebound is livelier.
  auto rebound = [](double wall_mass_over_m) {
    Settings s;
    s.gravity = {0, 0, 0};
    System sys(s, testing::study_materials(0.16, 0.44, 0.0, 0.3, 0.0, 0.0));
    Wall floor = testing::floor_plane();
    const double m = 2700.0 * 4.0 / 3.0 * 3.141592653589793 * kR * kR * kR;
    floor.mass = wall_mass_over_m * m;
    sys.add_wall(floor);
    sys.add_sphere(kR, 0, {{0, 0, kR + 1e-7}, {}, {0, 0, -0.5}, {}});
    sys.initialize();
    for (int k = 0; k < 100000 && sys.body_velocity()[0].z < 0.0; ++k) sys.step();
    for (int k = 0; k < 100000 && sys.body_position()[0].z < kR; ++k) sys.step();
    return sys.body_velocity()[0].z / 0.5;
  };
  const double e_rigid = rebound(0.0), e_light = rebound(1.0);
  EXPECT_NEAR(e_rigid, 0.3, 0.01);
  EXPECT_GT(e_light, e_rigid + 0.05);
}

}  // namespace
}  // namespace dem

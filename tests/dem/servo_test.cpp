// Servo wall: a platen under force control compresses a column of spheres in a smooth drum
// until it carries the set force; at rest the floor carries the same force plus the weight.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "dem/system.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

struct ServoRun {
  double platen_load = 0, floor_load = 0, weight = 0;
  double overshoot = 0;    ///< largest load above the target, over the target [-]
  double settle_time = 0;  ///< last time the load was outside +-1 % of the target [s]
  double kinetic = 0;      ///< [J] at the end
};

ServoRun servo_column(double target, double seconds) {
  Settings s;
  // Smooth walls (mu = 0 against steel): no Janssen arching, the floor sees the full load.
  System sys(s, testing::study_materials(0.16, 0.44, 0.0, 0.23, 0.0, 0.0));
  sys.add_wall(testing::floor_plane());
  Wall drum;
  drum.name = "drum";
  drum.kind = WallKind::kCylinder;
  drum.material = 1;
  drum.radius = 0.0036;
  sys.add_wall(drum);
  Wall platen;
  platen.name = "platen";
  platen.material = 1;
  platen.normal = {0, 0, -1};
  platen.radius = 0.0036;
  platen.servo = {true, target, 0.05, 0.5};
  // A column of five spheres stacked exactly on the axis of a drum just wider than them:
  // every force is axial, the column cannot buckle.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  double weight = 0, top = 0;
  for (int k = 0; k < 5; ++k) {
    const double r = 3.3e-3 + 1e-4 * u(rng);
    const Vec3 x{0, 0, top + r};
    top += 2 * r;
    const int b = sys.add_sphere(r, 0, {x, {}, {}, {}});
    weight += sys.body_mass()[b] * 9.81;
  }
  platen.point = {0, 0, top + 1e-3};
  const int p = sys.add_wall(platen);
  sys.initialize();
  ServoRun r;
  r.weight = weight;
  const int n = static_cast<int>(seconds / sys.dt());
  for (int k = 0; k < n; ++k) {
    sys.step();
    const double load = -dot(sys.wall_force(p), sys.walls()[p].normal);
    r.overshoot = std::max(r.overshoot, (load - target) / target);
    if (std::abs(load - target) > 0.01 * target) r.settle_time = sys.time();
  }
  r.platen_load = -dot(sys.wall_force(p), sys.walls()[p].normal);
  r.floor_load = -sys.wall_force(0).z;
  const Energy e = sys.energy();
  r.kinetic = e.kinetic_translational + e.kinetic_rotational;
  return r;
}

TEST(ServoWall, ColumnCarriesTheSetForceWithinOnePercentAtRest) {
  const double target = 20.0;  // [N]
  const ServoRun r = servo_column(target, 0.06);
  EXPECT_NEAR(r.platen_load, target, 0.01 * target);
  EXPECT_NEAR(r.floor_load, target + r.weight, 0.01 * target);
  EXPECT_LT(r.kinetic, 1e-9);
  EXPECT_LT(r.settle_time, 0.04);
  RecordProperty("overshoot", std::to_string(r.overshoot));
  RecordProperty("settle_time_s", std::to_string(r.settle_time));
  std::printf("servo: load %.4f N (target %.1f), floor %.4f N, overshoot %.3f, settled %.4f s\n",
              r.platen_load, target, r.floor_load, r.overshoot, r.settle_time);
}

/// A column of three spheres on a floor under a servo platen touching it (target 0 N).
struct Column {
  System sys;
  int platen = 0;
};
Column servo_column_system() {
  System sys(Settings{}, testing::study_materials(0.16, 0.44, 0.0, 0.23, 0.0, 0.0));
  sys.add_wall(testing::floor_plane());
  double top = 0;
  for (int k = 0; k < 3; ++k) {
    const double r = 3.0e-3 + 1e-4 * k;
    sys.add_sphere(r, 0, {{0, 0, top + r}, {}, {}, {}});
    top += 2 * r;
  }
  Wall platen;
  platen.name = "platen";
  platen.material = 1;
  platen.normal = {0, 0, -1};
  platen.radius = 0.0036;
  platen.point = {0, 0, top - 2e-6};  // touching: the servo acts from the first step
  platen.servo = {true, 0.0, 0.05, 0.5};
  const int p = sys.add_wall(platen);
  sys.initialize();
  return {std::move(sys), p};
}

TEST(ServoWall, TargetOnlySetterRespondsAsSetWallServoWithTheSameTarget) {
  Column a = servo_column_system(), b = servo_column_system();
  const ServoControl base = a.sys.walls()[a.platen].servo;
  for (int k = 0; k < 1000; ++k) {
    const double target = 5.0 + 0.01 * k;  // a ramp [N], as a stress program sets it
    ServoControl c = base;
    c.target_force = target;
    a.sys.set_wall_servo(a.platen, c);
    b.sys.set_wall_servo_target(b.platen, target);
    a.sys.step();
    b.sys.step();
  }
  EXPECT_EQ(b.sys.walls()[b.platen].servo.target_force, a.sys.walls()[a.platen].servo.target_force);
  EXPECT_EQ(b.sys.walls()[b.platen].point.z, a.sys.walls()[a.platen].point.z);
  EXPECT_EQ(b.sys.wall_force(b.platen).z, a.sys.wall_force(a.platen).z);
  EXPECT_GT(a.sys.wall_force(a.platen).z, 0.0);  // the platen did reach the column
}

TEST(ServoWall, TargetOnlySetterRefusesAWallWithoutServoAndABadTarget) {
  Column c = servo_column_system();
  EXPECT_THROW(c.sys.set_wall_servo_target(0, 1.0), std::invalid_argument);  // the floor
  EXPECT_THROW(c.sys.set_wall_servo_target(c.platen, -1.0), std::invalid_argument);
  EXPECT_THROW(c.sys.set_wall_servo_target(c.platen, std::nan("")), std::invalid_argument);
  EXPECT_THROW(c.sys.set_wall_servo_target(c.platen, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(c.sys.set_wall_servo_target(7, 1.0), std::out_of_range);
  c.sys.set_wall_servo_target(c.platen, 3.5);
  EXPECT_EQ(c.sys.walls()[c.platen].servo.target_force, 3.5);
  try {
    c.sys.set_wall_servo_target(c.platen, -2.0);
    ADD_FAILURE() << "a negative target was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'platen'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.sys.walls()[c.platen].servo.target_force, 3.5);  // a refused target changes nothing
}

}  // namespace
}  // namespace dem

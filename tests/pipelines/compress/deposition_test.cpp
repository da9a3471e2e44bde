// The deposition shared by compress and repose: the rms speed of the bodies and the loop that
// steps until it is below deposition.settle_speed, or refuses naming deposition.max_time.
#include "pipelines/compress/deposition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace pipelines {
namespace {

dem::MaterialTable gangue() {
  dem::MaterialTable t;
  const int g = t.add({"gangue", 2700.0, 15e9, 0.0, 0.19});
  t.set_interaction(g, g, {0.3, 0.5, 0.0});
  return t;
}

/// One sphere of 5 mm on a floor plane, `drop` above touching it, with velocity `v`.
dem::System sphere_on_floor(double drop, const dem::Vec3& v, const dem::Vec3& gravity) {
  dem::Settings s;
  s.gravity = gravity;
  dem::System sys(s, gangue());
  dem::Wall floor;
  floor.name = "floor";
  floor.normal = {0, 0, 1};
  sys.add_wall(floor);
  sys.add_sphere(0.005, 0, {{0, 0, 0.005 + drop}, {}, v, {}});
  sys.initialize();
  return sys;
}

TEST(Deposition, RmsSpeedOfOneMovingSphereIsItsSpeed) {
  const dem::System sys = sphere_on_floor(0.01, {0.3, 0.0, -0.4}, {0, 0, 0});
  const double mass = sys.body_mass()[0];
  EXPECT_NEAR(rms_speed(sys, mass), 0.5, 1e-12);       // sqrt(0.3^2 + 0.4^2), no rotation
  EXPECT_NEAR(rms_speed(sys, 4 * mass), 0.25, 1e-12);  // sqrt(2 KE / M) over a larger mass
}

TEST(Deposition, ADroppedSphereSettlesOnTheFloorAfterMinTime) {
  dem::System sys = sphere_on_floor(0.002, {}, {0, 0, -9.81});
  DepositionSpec dep;
  dep.settle_speed = 0.005;
  dep.check_interval = 1e-3;
  dep.min_time = 0.05;
  dep.max_time = 1.0;
  int checks = 0;
  const double v = deposit_until_settled(sys, dep, sys.body_mass()[0], "deposition", {},
                                         [&](double) { ++checks; });
  EXPECT_LT(v, dep.settle_speed);
  EXPECT_GE(sys.time(), dep.min_time);
  EXPECT_GE(checks, 40);                               // every check before min_time went on
  EXPECT_NEAR(sys.body_position()[0].z, 0.005, 1e-4);  // resting on the floor
}

TEST(Deposition, NotSettledByMaxTimeIsRefusedNamingTheKeys) {
  dem::System sys = sphere_on_floor(0.05, {}, {0, 0, -9.81});  // still falling at 10 ms
  DepositionSpec dep;
  dep.min_time = 0.0;
  dep.max_time = 0.01;
  try {
    deposit_until_settled(sys, dep, sys.body_mass()[0], "filling", {});
    FAIL() << "a falling sphere was taken as settled";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the filling did not settle"), std::string::npos) << m;
    EXPECT_NE(m.find("deposition.max_time = 0.01 s"), std::string::npos) << m;
    EXPECT_NE(m.find("deposition.settle_speed"), std::string::npos) << m;
  }
  EXPECT_GE(sys.time(), dep.max_time);
}

}  // namespace
}  // namespace pipelines

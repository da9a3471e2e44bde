// Wall geometry: a finite cylinder acts only from its chosen side (inner: a drum, outer: a
// post), never from behind and never beyond its ends; servo settings are validated.
#include "dem/walls.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "test_util.hpp"

namespace dem {
namespace {

Wall cylinder(CylinderSide side) {
  Wall w;
  w.name = side == CylinderSide::kInner ? "drum" : "post";
  w.kind = WallKind::kCylinder;
  w.material = 1;
  w.point = {0, 0, 0};
  w.normal = {0, 0, 1};
  w.radius = 0.02;
  w.length = 0.1;
  w.side = side;
  return w;
}

constexpr double kR = 2e-3;  // sphere radius [m]

TEST(CylinderWall, InnerFaceTouchesASphereInsideWithTheRadialOverlap) {
  const Wall w = cylinder(CylinderSide::kInner);
  const WallGap g = wall_gap(w, {0.0195, 0, 0.05}, kR);  // 0.5 mm from the face, inside
  EXPECT_NEAR(g.overlap, kR - 0.5e-3, 1e-15);
  EXPECT_NEAR(g.normal.x, -1.0, 1e-15);                      // towards the axis
  EXPECT_LT(wall_gap(w, {0.01, 0, 0.05}, kR).overlap, 0.0);  // far from the face
}

TEST(CylinderWall, InnerFaceIgnoresASphereOutside) {
  const Wall w = cylinder(CylinderSide::kInner);
  // Just outside the face (touching it from behind) and far outside: no false overlap.
  EXPECT_LT(wall_gap(w, {0.0205, 0, 0.05}, kR).overlap, 0.0);
  EXPECT_LT(wall_gap(w, {0.05, 0, 0.05}, kR).overlap, 0.0);
}

TEST(CylinderWall, OuterFaceTouchesASphereOutsideAndIgnoresOneInside) {
  const Wall w = cylinder(CylinderSide::kOuter);
  const WallGap g = wall_gap(w, {0, 0.0215, 0.05}, kR);  // 1.5 mm outside the face
  EXPECT_NEAR(g.overlap, kR - 1.5e-3, 1e-15);
  EXPECT_NEAR(g.normal.y, 1.0, 1e-15);                        // away from the axis
  EXPECT_LT(wall_gap(w, {0, 0.019, 0.05}, kR).overlap, 0.0);  // inside: behind the outer face
  EXPECT_LT(wall_gap(w, {0, 0.03, 0.05}, kR).overlap, 0.0);
}

TEST(CylinderWall, NeitherFaceActsBeyondEitherEnd) {
  for (CylinderSide side : {CylinderSide::kInner, CylinderSide::kOuter}) {
    const Wall w = cylinder(side);
    const double rho = side == CylinderSide::kInner ? 0.0195 : 0.0205;
    EXPECT_GT(wall_gap(w, {rho, 0, 0.001}, kR).overlap, 0.0);
    EXPECT_LT(wall_gap(w, {rho, 0, -0.001}, kR).overlap, 0.0);  // below the lower end
    EXPECT_LT(wall_gap(w, {rho, 0, 0.101}, kR).overlap, 0.0);   // above the upper end
  }
}

TEST(CylinderWall, ASphereBesideAFiniteDrumFeelsNoForceInARun) {
  // Before the back-side check, a sphere resting on the floor 1 mm outside the drum got
  // an overlap of its radius plus 1 mm and was shot into the drum.
  Settings s;
  System sys(s, testing::study_materials());
  sys.add_wall(testing::floor_plane());
  sys.add_wall(cylinder(CylinderSide::kInner));
  sys.add_sphere(kR, 0, {{0.021, 0, kR}, {}, {}, {}});
  sys.initialize();
  sys.step(2000);
  EXPECT_NEAR(sys.body_position()[0].x, 0.021, 1e-9);
  EXPECT_EQ(sys.wall_force(1).x, 0.0);
}

TEST(CylinderWall, ServoSettingsAreValidatedNamingTheField) {
  Wall w = testing::floor_plane();
  w.servo.enabled = true;
  w.servo.target_force = 10.0;
  w.servo.max_speed = 0.0;
  try {
    validate(w);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("servo.max_speed"), std::string::npos);
  }
  Wall c = cylinder(CylinderSide::kInner);
  c.servo = {true, 10.0, 0.1, 0.5};
  EXPECT_THROW(validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace dem

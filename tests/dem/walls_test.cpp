// Wall geometry: a finite cylinder acts only from its chosen side (inner: a drum, outer: a
// post), never from behind and never beyond its ends; a finite disc (a platen, an indenter)
// is a solid plate that acts with its face, its back and its rim; settings are validated.
#include "dem/walls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

/// A 60 mm indenter: a disc facing down (-z), face at z = 0.05 m, a solid rod 0.1 m long
/// behind it.
Wall indenter(double thickness = 0.1) {
  Wall w;
  w.name = "indenter";
  w.material = 1;
  w.point = {0, 0, 0.05};
  w.normal = {0, 0, -1};
  w.radius = 0.03;
  w.thickness = thickness;
  return w;
}

TEST(DiscWall, FaceContactIsTheHeightBelowItWithinTheRadius) {
  const WallGap g = disc_gap(indenter(), {0.01, 0.02, 0.0495}, kR);
  EXPECT_NEAR(g.overlap, kR - 0.5e-3, 1e-15);
  EXPECT_NEAR(g.normal.z, -1.0, 1e-15);
  EXPECT_LT(wall_gap(indenter(), {0.01, 0.02, 0.045}, kR).overlap, 0.0);  // 5 mm below
}

TEST(DiscWall, ASphereBesideTheRimTouchesTheEdgeWithTheNormalFromIt) {
  // Centre 1 mm outside the rim and 1 mm below the face: 1.414 mm from the edge circle.
  const Vec3 c{0.0, 0.031, 0.049};
  const WallGap g = wall_gap(indenter(), c, kR);
  EXPECT_NEAR(g.overlap, kR - std::sqrt(2.0) * 1e-3, 1e-15);
  EXPECT_NEAR(g.normal.y, std::sqrt(0.5), 1e-12);  // from the edge point (0, 0.03, 0.05)
  EXPECT_NEAR(g.normal.z, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(g.normal.x, 0.0, 1e-15);
  // Beside the rod's side, well above the face: the normal is radial.
  const WallGap side = wall_gap(indenter(), {-0.0315, 0, 0.09}, kR);
  EXPECT_NEAR(side.overlap, kR - 1.5e-3, 1e-15);
  EXPECT_NEAR(side.normal.x, -1.0, 1e-15);
  EXPECT_LT(wall_gap(indenter(), {0, 0.033, 0.049}, kR).overlap, 0.0);  // 3 mm off the rim
}

TEST(DiscWall, TheBackOfThePlateAndOfAThinDiscAct) {
  const WallGap back = wall_gap(indenter(0.01), {0, 0, 0.0615}, kR);  // back face at 0.06 m
  EXPECT_NEAR(back.overlap, kR - 1.5e-3, 1e-15);
  EXPECT_NEAR(back.normal.z, 1.0, 1e-15);
  const WallGap thin = wall_gap(indenter(0.0), {0, 0, 0.0505}, kR);  // above a thin disc
  EXPECT_NEAR(thin.overlap, kR - 0.5e-3, 1e-15);
  EXPECT_NEAR(thin.normal.z, 1.0, 1e-15);
}

TEST(DiscWall, ACentreInsideThePlateIsPushedOutThroughTheNearestSurface) {
  const Wall w = indenter(0.01);  // the plate spans z in [0.05, 0.06]
  const WallGap face = wall_gap(w, {0, 0, 0.051}, kR);
  EXPECT_NEAR(face.overlap, kR + 1e-3, 1e-15);
  EXPECT_NEAR(face.normal.z, -1.0, 1e-15);
  const WallGap back = wall_gap(w, {0, 0, 0.0585}, kR);
  EXPECT_NEAR(back.overlap, kR + 1.5e-3, 1e-15);
  EXPECT_NEAR(back.normal.z, 1.0, 1e-15);
  const WallGap rim = wall_gap(w, {0.0295, 0, 0.055}, kR);
  EXPECT_NEAR(rim.overlap, kR + 0.5e-3, 1e-15);
  EXPECT_NEAR(rim.normal.x, 1.0, 1e-15);
}

TEST(DiscWall, ASphereBesideTheRimIsPushedOffByTheDescendingIndenter) {
  // A sphere on the floor whose centre is 1 mm outside the rim of a descending indenter:
  // before the rim contact the indenter passed through it unfelt.
  Settings s;
  System sys(s, testing::study_materials());
  sys.add_wall(testing::floor_plane());
  Wall w = indenter();
  w.point = {0, 0, 3 * kR};
  w.velocity = {0, 0, -0.05};
  const int wi = sys.add_wall(w);
  const int b = sys.add_sphere(kR, 0, {{0.031, 0, kR}, {}, {}, {}});
  sys.initialize();
  double max_push = 0.0;
  const int n = static_cast<int>(2.5 * kR / 0.05 / sys.dt());  // the face ends at 0.5 kR
  for (int k = 0; k < n; ++k) {
    sys.step();
    max_push = std::max(max_push, sys.wall_force(wi).x);
  }
  const Vec3 x = sys.body_position()[b];
  EXPECT_GT(x.x, 0.03 + 0.9 * kR);  // off the rim: beside the rod, not under it
  EXPECT_GT(max_push, 0.0);         // the sphere pushed the rod back towards -x ... and itself +x
  EXPECT_GT(sys.body_velocity()[b].x, 0.0);
}

TEST(DiscWall, ASphereDroppedOntoTheTopOfTheIndenterRestsThere) {
  for (double thickness : {0.0, 0.01}) {
    Settings s;
    System sys(s, testing::study_materials());
    sys.add_wall(indenter(thickness));
    const double top = 0.05 + thickness;
    const int b = sys.add_sphere(kR, 0, {{0.01, 0, top + 3 * kR}, {}, {}, {}});
    sys.initialize();
    sys.step(static_cast<int>(0.2 / sys.dt()));
    const Vec3 x = sys.body_position()[b];
    EXPECT_NEAR(x.z, top + kR, 1e-6) << "thickness " << thickness;  // resting, tiny overlap
    EXPECT_LT(std::abs(sys.body_velocity()[b].z), 1e-3);
  }
}

TEST(DiscWall, AWidenedDiscReachesTheSphereBesideItsOldRim) {
  // A sphere resting on the floor 10 mm outside a resting indenter's rim, its top 0.1 mm into
  // the indenter's face height: untouched by the 30 mm disc, pressed down once the disc is
  // widened to 50 mm (the lists are rebuilt at once), and free again at 30 mm.
  Settings s;
  s.gravity = {0, 0, 0};
  System sys(s, testing::study_materials());
  sys.add_wall(testing::floor_plane());
  Wall w = indenter();
  w.point = {0, 0, 2 * kR - 1e-4};
  const int wi = sys.add_wall(w);
  sys.add_sphere(kR, 0, {{0.04, 0, kR}, {}, {}, {}});
  sys.initialize();
  sys.step(10);
  EXPECT_EQ(sys.wall_force(wi).z, 0.0);
  sys.set_wall_radius(wi, 0.05);
  sys.step(10);
  EXPECT_GT(sys.wall_force(wi).z, 0.0);  // the sphere pushes the face up
  sys.set_wall_radius(wi, 0.03);
  sys.step(1);
  EXPECT_EQ(sys.wall_force(wi).z, 0.0);
  try {
    sys.set_wall_radius(wi, -0.01);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sys.walls()[wi].radius, 0.03);  // unchanged by the refused value
}

TEST(DiscWall, ThicknessIsValidatedNamingTheField) {
  Wall w = indenter(-0.01);
  try {
    validate(w);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thickness"), std::string::npos);
  }
  Wall plane = testing::floor_plane();
  plane.thickness = 0.01;  // an infinite plane has no back
  EXPECT_THROW(validate(plane), std::invalid_argument);
  EXPECT_NO_THROW(validate(indenter()));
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

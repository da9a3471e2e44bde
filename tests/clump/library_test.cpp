#include "clump/library.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "clump/mass_properties.hpp"
#include "clump/mesh.hpp"

namespace clump {
namespace {

constexpr double kNaN = std::nan("");

core::LibraryEntry cell(core::ShapeClass c, double L, double I, double S, double elongation,
                        double flatness) {
  core::LibraryEntry e;
  e.size_class = "10-20 mm";
  e.shape = c;
  e.count = 4;
  e.mean_L_mm = L, e.mean_I_mm = I, e.mean_S_mm = S;
  e.mean_elongation = elongation, e.mean_flatness = flatness;
  return e;
}

TEST(Library, MeasuredDimensionsAreSortedLongestFirst) {
  const auto d = cell_dimensions_mm(cell(core::ShapeClass::kCone, 9, 16, 11, 0.7, 0.8), "lib");
  ASSERT_TRUE(d);
  EXPECT_EQ(*d, Eigen::Vector3d(16, 11, 9));
}

// Plan-view photos without a scale give no mm dimensions, only indices; the proportions come
// from elongation and flatness (or the class's typical flatness when no side view measured it).
TEST(Library, UnscaledCellsGetProportionsFromTheirIndices) {
  const auto u =
      cell_dimensions_mm(cell(core::ShapeClass::kEllipsoid, kNaN, kNaN, kNaN, 0.8, kNaN), "lib");
  ASSERT_TRUE(u);
  EXPECT_DOUBLE_EQ((*u)(0), kUnscaledLength_mm);
  EXPECT_NEAR((*u)(1) / (*u)(0), 0.8, 1e-12);
  EXPECT_NEAR((*u)(2) / (*u)(1), 0.75, 1e-12);  // typical flatness of a non-sheet
  // Scaled plan view, no thickness: L and I kept, S from the class's typical flatness.
  const auto s = cell_dimensions_mm(cell(core::ShapeClass::kSheet, 16, 12, kNaN, 0.75, kNaN), "l");
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ((*s)(0), 16);
  EXPECT_DOUBLE_EQ((*s)(1), 12);
  EXPECT_NEAR((*s)(2), 0.3 * 12, 1e-12);
  // Measured flatness wins over the typical one.
  const auto f = cell_dimensions_mm(cell(core::ShapeClass::kSheet, 16, 12, kNaN, 0.75, 0.4), "l");
  EXPECT_NEAR((*f)(2), 0.4 * 12, 1e-12);
}

TEST(Library, EmptyOrUnmeasurableCellsHaveNoSurfaceAndBadOnesNameTheFile) {
  core::LibraryEntry empty = cell(core::ShapeClass::kPrism, 8, 5, 3, 0.6, 0.6);
  empty.count = 0;
  EXPECT_FALSE(cell_dimensions_mm(empty, "lib"));
  EXPECT_FALSE(
      cell_dimensions_mm(cell(core::ShapeClass::kPrism, kNaN, kNaN, kNaN, kNaN, kNaN), "l"));
  try {
    cell_dimensions_mm(cell(core::ShapeClass::kPrism, 8, 5, -3, 0.6, 0.6), "my_library.json");
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("my_library.json"), std::string::npos);
    EXPECT_NE(std::string(ex.what()).find("prism"), std::string::npos);
  }
}

core::OutlineMm ellipse_mm(double a, double b, int n = 64) {
  core::OutlineMm o;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    o.push_back({a * std::cos(t), b * std::sin(t)});
  }
  return o;
}

// A plan ellipse with no side view lofts into the ellipsoid of its S: the plan's own width
// profile scaled to S, elliptic sections.
TEST(Library, RepresentativeWithoutASideViewTakesItsPlanProfileScaledToS) {
  const core::LibraryEntry e = cell(core::ShapeClass::kEllipsoid, 20, 12, 6, 0.6, 0.5);
  core::Representative r;
  r.photo = "p.png";
  r.particle_id = 3;
  r.weight = 1;
  r.plan_mm = ellipse_mm(10, 6, 256);
  r.S_mm = 6;
  const TriMesh m = representative_surface(r, e, "lib.json");
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).describe();
  const double exact = std::numbers::pi / 6 * 20 * 12 * 6;
  EXPECT_NEAR(mesh_mass_properties(m).volume / exact, 1.0, 0.02);
  // Without its own S the cell's mean S is used; a class with no S at all takes the typical
  // flatness.
  r.S_mm = kNaN;
  EXPECT_NEAR(mesh_mass_properties(representative_surface(r, e, "lib.json")).volume / exact, 1.0,
              0.02);
  r.plan_mm.resize(2);
  try {
    representative_surface(r, e, "lib.json");
    ADD_FAILURE() << "a 2-point outline was accepted";
  } catch (const std::invalid_argument& ex) {
    const std::string w = ex.what();
    EXPECT_NE(w.find("lib.json"), std::string::npos) << w;
    EXPECT_NE(w.find("particle 3 of p.png"), std::string::npos) << w;
  }
}

// Issue 12's check: the loft of a box's plan and side within 2 % in volume (a sheet's
// near-rectangular sections); a prism's section is angular (a rhombus), a cylinder's elliptic.
TEST(Library, RepresentativeWithASideViewIsThePlanAndSideIntersection) {
  core::Representative r;
  r.weight = 1;
  r.plan_mm = {{-15, -5}, {15, -5}, {15, 5}, {-15, 5}};
  r.side_mm = {{-14, -2}, {14, -2}, {14, 2}, {-14, 2}};  // stretched onto the plan's 30 mm
  const double box = 30 * 10 * 4;
  const double sheet =
      mesh_mass_properties(
          representative_surface(r, cell(core::ShapeClass::kSheet, 30, 10, 4, 0.33, 0.4), "l"))
          .volume;
  const double super8 = std::pow(std::tgamma(1 + 1.0 / 8), 2) / std::tgamma(1 + 2.0 / 8);
  EXPECT_NEAR(sheet / (box * super8), 1.0, 0.02);
  EXPECT_GT(sheet / box, 0.95);
  const double prism =
      mesh_mass_properties(
          representative_surface(r, cell(core::ShapeClass::kPrism, 30, 10, 4, 0.33, 0.4), "l"))
          .volume;
  EXPECT_NEAR(prism / (box / 2), 1.0, 0.02);
  const double cyl =
      mesh_mass_properties(
          representative_surface(r, cell(core::ShapeClass::kCylinder, 30, 10, 4, 0.33, 0.4), "l"))
          .volume;
  EXPECT_NEAR(cyl / (box * std::numbers::pi / 4), 1.0, 0.02);
}

}  // namespace
}  // namespace clump

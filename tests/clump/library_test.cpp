#include "clump/library.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace clump

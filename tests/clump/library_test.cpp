#include "clump/library.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

namespace clump {
namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("gangue_lib_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(Library, NestedSizeAndShapeClasses) {
  const auto p = write("nested.json", R"({
    "size_classes": [
      {"size_class": "10-20", "shape_classes": {
         "ellipsoid": {"count": 30, "ratio": 0.3, "mean_dimensions_mm": {"L": 18, "I": 12, "S": 9},
                       "representative_outlines": [[[0,0],[1,0],[1,1],[0,1]]]},
         "sheet": {"count": 0, "mean_dimensions_mm": {"L": 1, "I": 1, "S": 1}},
         "cone": {"count": 12, "ratio": 0.12, "mean_dimensions_mm": [9, 16, 11]}}},
      {"size_class": [20, 30], "shape_classes": [
         {"shape_class": "cylinder", "n": 5, "L_mm": 28, "I_mm": 14, "S_mm": 13}]}
    ]})");
  auto e = read_shape_library(p);
  ASSERT_EQ(e.size(), 3u);
  std::sort(e.begin(), e.end(), [](const LibraryEntry& a, const LibraryEntry& b) {
    return std::make_pair(a.size_class, int(a.shape) != int(ShapeClass::kEllipsoid)) <
           std::make_pair(b.size_class, int(b.shape) != int(ShapeClass::kEllipsoid));
  });
  EXPECT_EQ(e[0].size_class, "10-20");
  EXPECT_EQ(e[0].shape, ShapeClass::kEllipsoid);
  EXPECT_EQ(e[0].count, 30);
  EXPECT_DOUBLE_EQ(e[0].ratio, 0.3);
  EXPECT_EQ(e[0].outlines_mm.size(), 1u);
  EXPECT_EQ(e[1].shape, ShapeClass::kCone);
  EXPECT_DOUBLE_EQ(e[1].L_mm, 16);  // sorted L >= I >= S
  EXPECT_DOUBLE_EQ(e[1].S_mm, 9);
  EXPECT_EQ(e[2].size_class, "20-30");
  EXPECT_EQ(e[2].shape, ShapeClass::kCylinder);
  EXPECT_EQ(e[2].count, 5);
}

// The layout `gangue shape` writes (gangue.shape.library/1): plan-view photos without a scale
// give no mm dimensions, only indices; the proportions come from elongation and flatness
// (or the class's typical flatness when no side view measured it).
TEST(Library, UnscaledShapeLibraryGivesProportionsFromIndices) {
  const auto p = write("unscaled.json", R"({"schema": "gangue.shape.library/1", "classes": [
      {"count": 8, "shape": "ellipsoid", "size_class": "unscaled", "mean_L_mm": null,
       "mean_I_mm": null, "mean_S_mm": null, "outlines_mm": [],
       "mean_indices": {"elongation_I_L": 0.8, "flatness_S_I": null}},
      {"count": 2, "shape": "sheet", "size_class": "10-20", "mean_L_mm": 16, "mean_I_mm": 12,
       "mean_S_mm": null, "mean_indices": {"elongation_I_L": 0.75, "flatness_S_I": null}}]})");
  auto e = read_shape_library(p);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].shape, ShapeClass::kEllipsoid);
  EXPECT_NEAR(e[0].I_mm / e[0].L_mm, 0.8, 1e-12);
  EXPECT_NEAR(e[0].S_mm / e[0].I_mm, 0.75, 1e-12);  // typical flatness of a non-sheet
  EXPECT_EQ(e[1].shape, ShapeClass::kSheet);
  EXPECT_DOUBLE_EQ(e[1].L_mm, 16);
  EXPECT_DOUBLE_EQ(e[1].I_mm, 12);
  EXPECT_NEAR(e[1].S_mm, 0.3 * 12, 1e-12);
}

TEST(Library, FlatListAndErrorsNameTheFile) {
  const auto p = write("flat.json", R"({"entries": [
      {"size_class": "0-10", "class": "prism", "mean_L_mm": 8, "mean_I_mm": 5, "mean_S_mm": 3}]})");
  const auto e = read_shape_library(p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].shape, ShapeClass::kPrism);
  const auto none = write("none.json", R"({"photos": 3})");
  try {
    read_shape_library(none);
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("gangue_lib_none.json"), std::string::npos);
  }
  EXPECT_THROW(read_shape_library(write("bad.json", "{")), std::runtime_error);
}

}  // namespace
}  // namespace clump

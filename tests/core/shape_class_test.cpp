#include "core/shape_class.hpp"

#include <gtest/gtest.h>

namespace core {
namespace {

TEST(ShapeClass, NamesParseBackInTheStudyOrder) {
  const char* names[] = {"ellipsoid", "cone", "sheet", "prism", "cylinder"};
  ASSERT_EQ(kShapeClasses.size(), 5u);
  for (int k = 0; k < kNumShapeClasses; ++k) {
    EXPECT_EQ(static_cast<int>(kShapeClasses[k]), k);
    EXPECT_EQ(shape_name(kShapeClasses[k]), names[k]);
    EXPECT_EQ(parse_shape_class(names[k]), kShapeClasses[k]);
  }
  EXPECT_EQ(shape_class_list(), "ellipsoid, cone, sheet, prism, cylinder");
}

TEST(ShapeClass, ParsingIgnoresCaseAndKnowsTheAdjectives) {
  EXPECT_EQ(parse_shape_class("Cone"), ShapeClass::kCone);
  EXPECT_EQ(parse_shape_class("PRISMATIC"), ShapeClass::kPrism);
  EXPECT_EQ(parse_shape_class("plate"), ShapeClass::kSheet);
  EXPECT_EQ(parse_shape_class("flaky"), ShapeClass::kSheet);
  EXPECT_EQ(parse_shape_class("cylindrical"), ShapeClass::kCylinder);
  EXPECT_FALSE(try_parse_shape_class("cube"));
  try {
    parse_shape_class("cube");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'cube'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cylinder"), std::string::npos);
  }
}

TEST(ShapeClass, DefaultProportionsAreValid) {
  for (ShapeClass c : kShapeClasses) {
    const ShapeProportions p = default_proportions(c);
    EXPECT_GE(p.elongation, 1.0) << shape_name(c);
    EXPECT_GT(p.flatness, 0.0) << shape_name(c);
    EXPECT_LE(p.flatness, 1.0) << shape_name(c);
  }
  // A sheet is the flat one (S/I below the other classes').
  for (ShapeClass c : kShapeClasses) {
    if (c == ShapeClass::kSheet) continue;
    EXPECT_LT(default_proportions(ShapeClass::kSheet).flatness, default_proportions(c).flatness);
  }
}

}  // namespace
}  // namespace core

#include "shape/classify.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shape {
namespace {

const double kNaN = std::nan("");

bool lists(const Classification& c, ShapeClass s) {
  return std::find(c.cannot_tell_apart.begin(), c.cannot_tell_apart.end(), s) !=
         c.cannot_tell_apart.end();
}

TEST(Classify, PlanViewPrototypes) {
  // Triangle (rho 1/2), ellipse (pi/4), stocky and slender rectangles.
  EXPECT_EQ(classify({0.8, 0.52, kNaN, kNaN}).shape, ShapeClass::kCone);
  EXPECT_EQ(classify({0.7, std::numbers::pi / 4, kNaN, kNaN}).shape, ShapeClass::kEllipsoid);
  EXPECT_EQ(classify({0.8, 0.97, kNaN, kNaN}).shape, ShapeClass::kPrism);
  EXPECT_EQ(classify({0.33, 0.95, kNaN, kNaN}).shape, ShapeClass::kCylinder);
}

TEST(Classify, PlanViewOnlySaysSheetIsUnknown) {
  const Classification c = classify({0.7, 0.78, kNaN, kNaN});
  EXPECT_TRUE(lists(c, ShapeClass::kSheet));
  EXPECT_NE(c.reason.find("plan view only"), std::string::npos);
  EXPECT_NEAR(c.confidence, 1.0, 1e-12);
}

TEST(Classify, ThicknessFindsSheets) {
  const Classification c = classify({0.7, 0.78, 0.25, kNaN});
  EXPECT_EQ(c.shape, ShapeClass::kSheet);
  EXPECT_FALSE(lists(c, ShapeClass::kSheet));
  EXPECT_EQ(classify({0.7, 0.78, 0.8, kNaN}).shape, ShapeClass::kEllipsoid);
}

TEST(Classify, BorderlineCasesAreReportedAmbiguous) {
  // Rectangularity between oval and box, elongation between stocky and slender.
  const Classification c = classify({0.52, 0.86, 0.8, kNaN});
  EXPECT_LT(c.confidence, 0.8);
  EXPECT_FALSE(c.cannot_tell_apart.empty());
}

TEST(Classify, SideViewSharpensCone) {
  const Classification plan = classify({0.8, 0.66, 0.8, kNaN});
  const Classification both = classify({0.8, 0.66, 0.8, 0.52});
  EXPECT_EQ(both.shape, ShapeClass::kCone);
  EXPECT_GT(both.confidence, plan.confidence);
}

TEST(Classify, RefusesNonFiniteIndices) {
  EXPECT_THROW(classify({kNaN, 0.5, kNaN, kNaN}), std::invalid_argument);
}

}  // namespace
}  // namespace shape

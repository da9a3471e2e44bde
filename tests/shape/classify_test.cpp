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

ClassifierInput with_harmonics(double elongation, double rectangularity, double triangularity,
                               double squareness) {
  ClassifierInput in{elongation, rectangularity, kNaN, kNaN};
  in.triangularity = triangularity;
  in.squareness = squareness;
  return in;
}

// Where rectangularity sits between its ramps the Fourier harmonics decide, at the values of
// the regular outlines (triangle |Z_-2|/|Z_1| = 1/4, square |Z_-3|/|Z_1| = 1/9, ellipse 0 for
// both; tests/shape/fourier_descriptors_test.cpp); a clear rectangularity is not overturned.
TEST(Classify, FourierHarmonicsDecideBetweenTheRamps) {
  // rho 0.66: half triangular, half oval by rectangularity.
  EXPECT_EQ(classify(with_harmonics(0.8, 0.66, 0.25, 0.0)).shape, ShapeClass::kCone);
  EXPECT_EQ(classify(with_harmonics(0.8, 0.66, 0.0, 0.0)).shape, ShapeClass::kEllipsoid);
  // rho 0.85: half oval, half box.
  EXPECT_EQ(classify(with_harmonics(0.8, 0.85, 0.0, 1.0 / 9)).shape, ShapeClass::kPrism);
  EXPECT_EQ(classify(with_harmonics(0.3, 0.85, 0.0, 1.0 / 9)).shape, ShapeClass::kCylinder);
  EXPECT_EQ(classify(with_harmonics(0.8, 0.85, 0.0, 0.0)).shape, ShapeClass::kEllipsoid);
  // A clear triangle by rectangularity stays a cone whatever the harmonics say.
  const Classification c = classify(with_harmonics(0.8, 0.52, 0.0, 0.0));
  EXPECT_EQ(c.shape, ShapeClass::kCone);
  EXPECT_NEAR(c.scores[static_cast<int>(ShapeClass::kCone)], 2.0 / 3, 1e-12);
  EXPECT_NE(c.reason.find("triangularity 0.000, squareness 0.000"), std::string::npos);
  // Without harmonics nothing changes; one without the other is refused.
  EXPECT_NEAR(classify({0.8, 0.66, kNaN, kNaN}).scores[static_cast<int>(ShapeClass::kCone)], 0.5,
              1e-12);
  EXPECT_THROW(classify(with_harmonics(0.8, 0.66, 0.25, kNaN)), std::invalid_argument);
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

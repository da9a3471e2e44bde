#include "shape/indices.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.hpp"

namespace shape {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Indices, DiscIsRoundAndCircular) {
  const ShapeIndices s = shape_indices(test::ellipse_outline(50, 50, 1440));
  EXPECT_NEAR(s.equivalent_diameter, 100, 0.01);
  EXPECT_NEAR(s.circularity, 1, 1e-3);
  EXPECT_NEAR(s.solidity, 1, 1e-6);
  EXPECT_NEAR(s.convexity, 1, 1e-6);
  EXPECT_NEAR(s.rectangularity, kPi / 4, 1e-3);
  EXPECT_NEAR(s.elongation, 1, 1e-3);
  EXPECT_NEAR(s.circle_ratio, 1, 0.02);
  EXPECT_NEAR(s.roundness, 1, 0.02);
  EXPECT_LT(s.angularity, 0.005);
  EXPECT_TRUE(std::isnan(s.thickness));
  EXPECT_EQ(s.zingg, Zingg::kUnknown);
}

TEST(Indices, RectangleTriangleEllipseRectangularity) {
  Outline rect(4, 2);
  rect << 0, 0, 40, 0, 40, 10, 0, 10;
  const ShapeIndices r = shape_indices(rect, 8.0);
  EXPECT_NEAR(r.rectangularity, 1, 1e-9);
  EXPECT_NEAR(r.length, 40, 1e-9);
  EXPECT_NEAR(r.width, 10, 1e-9);
  EXPECT_NEAR(r.elongation, 0.25, 1e-9);
  EXPECT_NEAR(r.flatness, 0.8, 1e-9);
  EXPECT_EQ(r.zingg, Zingg::kRod);
  EXPECT_NEAR(shape_indices(test::regular_polygon(3, 30)).rectangularity, 0.5, 1e-9);
  Outline scalene(3, 2);
  scalene << 0, 0, 50, 0, 12, 20;
  EXPECT_NEAR(shape_indices(scalene).rectangularity, 0.5, 1e-9);
  EXPECT_NEAR(shape_indices(test::ellipse_outline(60, 20, 1440)).rectangularity, kPi / 4, 1e-3);
}

TEST(Indices, ZinggClasses) {
  EXPECT_EQ(zingg_class(0.9, 0.9), Zingg::kEquant);
  EXPECT_EQ(zingg_class(0.9, 0.3), Zingg::kDisc);
  EXPECT_EQ(zingg_class(0.3, 0.9), Zingg::kRod);
  EXPECT_EQ(zingg_class(0.3, 0.3), Zingg::kBlade);
  EXPECT_EQ(zingg_class(0.9, std::nan("")), Zingg::kUnknown);
}

TEST(Indices, SharpCornersLowerRoundness) {
  // Wadell roundness: square has sharp corners, so R << 1; a disc R = 1.
  const ShapeIndices sq = shape_indices(test::regular_polygon(4, 50, 0.3));
  EXPECT_LT(sq.roundness, 0.25);
  EXPECT_EQ(sq.n_corners, 4);
  const ShapeIndices tri = shape_indices(test::regular_polygon(3, 50, 0.3));
  EXPECT_LT(tri.roundness, 0.25);
  EXPECT_EQ(tri.n_corners, 3);
  // A 2:1 ellipse: radius of curvature at the ends b^2/a = r_ins / 2.
  const ShapeIndices el = shape_indices(test::ellipse_outline(60, 30, 1440));
  EXPECT_GT(el.roundness, 0.4);
  EXPECT_LT(el.roundness, 0.8);
  EXPECT_EQ(el.n_corners, 2);
}

TEST(Indices, AngularityGrowsWithCorners) {
  const double el = shape_indices(test::ellipse_outline(60, 30, 1440)).angularity;
  const double sq = shape_indices(test::regular_polygon(4, 50)).angularity;
  const double tri = shape_indices(test::regular_polygon(3, 50)).angularity;
  EXPECT_LT(el, 0.005);
  EXPECT_GT(sq, 0.03);
  EXPECT_GT(tri, sq);
}

TEST(Indices, RejectsDegenerateOutline) {
  EXPECT_THROW(shape_indices(Outline(2, 2)), std::invalid_argument);
  Outline line(3, 2);
  line << 0, 0, 1, 1, 2, 2;
  EXPECT_THROW(shape_indices(line), std::invalid_argument);
}

}  // namespace
}  // namespace shape

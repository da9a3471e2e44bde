#include "shape/contour.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_util.hpp"

namespace shape {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Contour, DiscAreaPerimeterCentroid) {
  const Outline c = test::ellipse_outline(10, 10, 2000, 3, -4);
  EXPECT_NEAR(area(c), kPi * 100, 1e-3 * kPi * 100);
  EXPECT_NEAR(perimeter(c), 2 * kPi * 10, 1e-4 * 2 * kPi * 10);
  EXPECT_NEAR(centroid(c).x(), 3, 1e-9);
  EXPECT_NEAR(centroid(c).y(), -4, 1e-9);
  EXPECT_GT(signed_area(c), 0);  // counter-clockwise, y up
  EXPECT_LT(signed_area(c.colwise().reverse()), 0);
  EXPECT_GT(signed_area(counter_clockwise(c.colwise().reverse())), 0);
}

TEST(Contour, ResampleKeepsSquarePerimeterAndSpacing) {
  Outline sq(4, 2);
  sq << 0, 0, 2, 0, 2, 2, 0, 2;
  const Outline r = resample_arc_length(sq, 16);
  ASSERT_EQ(r.rows(), 16);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR((r.row((i + 1) % 16) - r.row(i)).norm(), 0.5, 1e-12);
  EXPECT_NEAR(perimeter(r), 8, 1e-12);
  EXPECT_THROW(resample_arc_length(sq, 2), std::invalid_argument);
}

TEST(Contour, RectangleHullBoundingRectFeret) {
  Outline rect = test::rotate_scale_shift((Outline(4, 2) << -3, -1, 3, -1, 3, 1, -3, 1).finished(),
                                          0.3, 1, 5, 5);
  const BoundingRect br = min_area_rect(rect);
  EXPECT_NEAR(br.length, 6, 1e-9);
  EXPECT_NEAR(br.width, 2, 1e-9);
  EXPECT_NEAR(br.angle_rad, 0.3, 1e-9);
  const Feret f = feret_diameters(rect);
  EXPECT_NEAR(f.max, std::sqrt(40.0), 1e-9);
  EXPECT_NEAR(f.min, 2, 1e-9);
  EXPECT_NEAR(area(convex_hull(rect)), 12, 1e-9);
}

TEST(Contour, EllipseBoundingRectIsAxes) {
  const BoundingRect br = min_area_rect(test::ellipse_outline(75, 25, 3600));
  EXPECT_NEAR(br.length, 150, 1e-3);
  EXPECT_NEAR(br.width, 50, 1e-3);
}

TEST(Contour, InscribedRadiusOfDiscAndSquare) {
  EXPECT_NEAR(inscribed_radius(test::ellipse_outline(20, 20, 720)), 20, 20 * 0.01);
  EXPECT_NEAR(inscribed_radius(test::ellipse_outline(30, 10, 720)), 10, 30 * 0.01);
  EXPECT_NEAR(inscribed_radius(test::regular_polygon(4, std::sqrt(2.0), kPi / 4)), 1, 0.01);
}

TEST(Contour, IsoContourOfSampledDiscIsSubPixel) {
  // A radial field f = R - r sampled on a grid: its zero level is the circle of radius R.
  const int w = 64, h = 64;
  const double R = 20.3, cx = 31.4, cy = 30.7;
  std::vector<float> v(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) v[y * w + x] = static_cast<float>(R - std::hypot(x - cx, y - cy));
  const Outline o = largest_iso_contour(v, w, h, 0.0);
  ASSERT_GT(o.rows(), 100);
  for (Eigen::Index i = 0; i < o.rows(); ++i)
    EXPECT_NEAR(std::hypot(o(i, 0) - cx, o(i, 1) - cy), R, 0.02);
  EXPECT_NEAR(area(o), kPi * R * R, 0.002 * kPi * R * R);
}

TEST(Contour, SmoothingShrinksLittle) {
  const Outline c = test::ellipse_outline(30, 30, 400);
  const Outline s = smooth_gaussian(c, 1.0);
  // Expected shrink sigma^2 / (2 R) = 1/60 of a unit.
  EXPECT_NEAR(std::sqrt(area(s) / kPi), 30 - 1.0 / 60, 0.01);
}

}  // namespace
}  // namespace shape

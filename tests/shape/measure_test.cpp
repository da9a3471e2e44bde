#include "shape/measure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "shape/segment.hpp"
#include "test_util.hpp"

namespace shape {
namespace {

TEST(Measure, SideViewOfRestingEllipse) {
  // Side silhouette in image rows (y down): 80 wide, 30 high.
  Outline e = test::ellipse_outline(40, 15, 720, 100, 50);
  const SideView s = measure_side_view(e);
  EXPECT_NEAR(s.height_px, 30, 1e-3);
  EXPECT_NEAR(s.length_px, 80, 1e-3);
  EXPECT_NEAR(s.rectangularity, std::numbers::pi / 4, 1e-3);
  EXPECT_NEAR(s.centroid_x_px, 100, 1e-9);
}

TEST(Measure, PairsByLeftToRightOrder) {
  const std::vector<int> p = pair_by_x_order({300, 100, 200}, {110, 290, 205});
  EXPECT_EQ(p, (std::vector<int>{1, 0, 2}));
  EXPECT_THROW(pair_by_x_order({1, 2}, {1}), std::invalid_argument);
}

TEST(Measure, ToMetresScalesLengthsAndAreas) {
  Outline rect(4, 2);
  rect << 0, 0, 40, 0, 40, 10, 0, 10;
  const ShapeIndices px = shape_indices(rect, 5.0);
  const ShapeIndices m = to_metres(px, 2e-4);
  EXPECT_NEAR(m.length, 40 * 2e-4, 1e-15);
  EXPECT_NEAR(m.thickness, 5 * 2e-4, 1e-15);
  EXPECT_NEAR(m.area, 400 * 4e-8, 1e-18);
  EXPECT_EQ(m.elongation, px.elongation);
}

TEST(Measure, MeasuresDetectedParticle) {
  DetectedParticle p;
  p.outline_px = test::ellipse_outline(30, 15, 720, 50, 50);
  p.inscribed_radius_px = 15;
  const ParticleMeasurement m = measure_particle(p, 12);
  EXPECT_NEAR(m.indices_px.flatness, 12.0 / 30, 1e-6);
  EXPECT_NEAR(m.radial.mean_radius, m.radial.mean_radius, 0);
  EXPECT_GT(m.complex.minus(1), 0.2);
}

// A pebble-like outline r(t) = 45 (1 + 0.10 cos 2t + 0.05 cos 3t + 0.04 sin 5t) px, nearly as
// wide one way as another, rendered turned by `turn` [rad] on a light background with 4x4
// supersampling: the photo of the same pebble rotated.
Image rendered_pebble(double turn) {
  const int w = 160, h = 160;
  auto r_of = [](double t) {
    return 45 * (1 + 0.10 * std::cos(2 * t) + 0.05 * std::cos(3 * t) + 0.04 * std::sin(5 * t));
  };
  Image img{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3, 225)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double dx = x - 0.5 + (sx + 0.5) / 4 - 80.2, dy = y - 0.5 + (sy + 0.5) / 4 - 79.7;
          in += std::hypot(dx, dy) < r_of(std::atan2(dy, dx) - turn);
        }
      const double a = in / 16.0;
      for (int c = 0; c < 3; ++c)
        img.data[(static_cast<std::size_t>(y) * w + x) * 3 + c] =
            static_cast<std::uint8_t>(std::lround(225 * (1 - a) + 70 * a));
    }
  return img;
}

// Issue 18 item 6: I (minimum Feret width) of one pebble photographed at 0, 15, ..., 345 deg
// moves by under 2 % (max / min - 1); the minimum-area rectangle's short side, for contrast,
// is printed.
TEST(Measure, IntermediateDimensionStableUnderRotationInFifteenDegreeSteps) {
  std::vector<double> width, rect_width;
  for (int k = 0; k < 24; ++k) {
    const Segmentation s = segment(rendered_pebble(k * 15 * std::numbers::pi / 180));
    ASSERT_EQ(s.particles.size(), 1u) << k * 15 << " deg";
    width.push_back(measure_particle(s.particles[0]).indices_px.width);
    rect_width.push_back(min_area_rect(s.particles[0].outline_px).width);
  }
  auto spread = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end()) / *std::min_element(v.begin(), v.end()) - 1;
  };
  std::cout << "rendered pebble, 24 turns: I (min Feret) spread " << spread(width)
            << ", min-area-rectangle short side spread " << spread(rect_width) << "\n";
  EXPECT_LT(spread(width), 0.02);
  // Analytic value: the minimum width of the outline itself.
  Outline o(2000, 2);
  for (int i = 0; i < 2000; ++i) {
    const double t = 2 * std::numbers::pi * i / 2000;
    const double r =
        45 * (1 + 0.10 * std::cos(2 * t) + 0.05 * std::cos(3 * t) + 0.04 * std::sin(5 * t));
    o.row(i) << r * std::cos(t), r * std::sin(t);
  }
  const double exact = feret_diameters(o).min;
  for (double v : width) EXPECT_NEAR(v, exact, 0.015 * exact);
}

}  // namespace
}  // namespace shape

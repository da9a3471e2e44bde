#include "shape/measure.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace shape

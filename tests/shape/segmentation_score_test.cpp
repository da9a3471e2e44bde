// label_overlap and score_segmentation: pixel counts, counts, one-to-one matches at IoU >= 0.5 and
// d_eq errors on label images whose overlaps are known exactly.
#include "shape/segmentation_score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace shape {
namespace {

// A w x h label image with the rectangle [x0, x0 + a) x [y0, y0 + b) set to `id`.
void fill(LabelImage& im, int x0, int y0, int a, int b, int id) {
  for (int y = y0; y < y0 + b; ++y)
    for (int x = x0; x < x0 + a; ++x) im.labels[static_cast<std::size_t>(y) * im.width + x] = id;
}

LabelImage blank(int w, int h) { return {w, h, std::vector<std::int32_t>(std::size_t(w) * h, 0)}; }

TEST(SegmentationScore, MatchesAtHalfIouAndMeasuresTheDiameterError) {
  LabelImage truth = blank(200, 100), det = blank(200, 100);
  fill(truth, 10, 10, 40, 40, 1);   // 1600 px
  fill(truth, 110, 10, 40, 40, 2);  // 1600 px
  fill(truth, 10, 80, 4, 4, 3);     // 16 px: d_eq 4.5 px, below the 20 px floor
  fill(det, 10, 10, 40, 50, 7);     // contains grain 1: IoU 1600 / 2000 = 0.8
  fill(det, 130, 10, 40, 40, 8);    // half over grain 2: IoU 800 / 2400 = 1/3, no match
  const SegmentationScore s = score_segmentation(truth, det);
  EXPECT_EQ(s.truth, 2);
  EXPECT_EQ(s.detected, 2);
  EXPECT_EQ(s.matched, 1);
  ASSERT_EQ(s.deq_error.size(), 1u);
  EXPECT_NEAR(s.deq_error[0], std::sqrt(2000.0 / 1600.0) - 1, 1e-12);
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
  // With no floor the small grain counts too.
  EXPECT_EQ(score_segmentation(truth, det, 0.0).truth, 3);
  SegmentationScore sum = s;
  sum += s;
  EXPECT_EQ(sum.matched, 2);
  EXPECT_EQ(sum.deq_error.size(), 2u);
}

TEST(SegmentationScore, LabelOverlapCountsEveryLabelAndSharedPixels) {
  LabelImage truth = blank(100, 50), det = blank(100, 50);
  fill(truth, 0, 0, 10, 10, 1);   // 100 px
  fill(truth, 50, 0, 20, 10, 2);  // 200 px
  fill(det, 5, 0, 10, 10, 4);     // 50 px on grain 1, 50 on background
  fill(det, 50, 0, 10, 10, 5);    // 100 px inside grain 2
  fill(det, 60, 0, 10, 10, 6);    // the other 100 px of grain 2
  const LabelOverlap o = label_overlap(truth, det);
  EXPECT_EQ(o.truth_px.at(1), 100);
  EXPECT_EQ(o.truth_px.at(2), 200);
  EXPECT_EQ(o.detected_px.at(4), 100);
  EXPECT_EQ(o.truth_covered_px.at(1), 50);
  EXPECT_EQ(o.truth_covered_px.at(2), 200);
  EXPECT_EQ(o.detected_on_background_px.at(4), 50);
  EXPECT_EQ(o.detected_on_background_px.count(5), 0u);
  EXPECT_EQ(o.shared_px.size(), 3u);
  EXPECT_EQ(o.shared_px.at({1, 4}), 50);
  EXPECT_EQ(o.shared_px.at({2, 5}), 100);
  EXPECT_EQ(o.shared_px.at({2, 6}), 100);
}

TEST(SegmentationScore, RefusesImagesOfDifferentSizes) {
  EXPECT_THROW(score_segmentation(blank(10, 10), blank(10, 11)), std::invalid_argument);
  EXPECT_THROW(label_overlap(blank(10, 10), blank(11, 10)), std::invalid_argument);
}

}  // namespace
}  // namespace shape

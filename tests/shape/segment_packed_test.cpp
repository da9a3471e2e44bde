// segment_packed() on the held-out tiles of samples/shape/packed_bed (the built-in model is
// trained on tiles 1, 2, 3, 5 only; scripts/train_packed_model.sh), against the hand masks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>

#include "shape/image.hpp"
#include "shape/segment.hpp"

namespace shape {
namespace {

namespace fs = std::filesystem;
const fs::path kTiles = fs::path(GANGUE_SOURCE_DIR) / "samples" / "shape" / "packed_bed";

struct Score {
  int truth = 0, det = 0, match = 0;
  std::vector<double> deq_err;
};

// Grains of >= 20 px equivalent diameter, matched one-to-one at IoU >= 0.5 (bench/shape_eval).
void score(const LabelImage& truth, const LabelImage& det, Score& s) {
  std::map<int, long> nt, nd;
  std::map<std::pair<int, int>, long> both;
  for (std::size_t i = 0; i < truth.labels.size(); ++i) {
    const int t = truth.labels[i], d = det.labels[i];
    if (t > 0) ++nt[t];
    if (d > 0) ++nd[d];
    if (t > 0 && d > 0) ++both[{t, d}];
  }
  auto deq = [](long n) { return std::sqrt(4.0 * n / std::numbers::pi); };
  for (const auto& [t, n] : nt) s.truth += deq(n) >= 20;
  for (const auto& [d, n] : nd) s.det += deq(n) >= 20;
  for (const auto& [key, n] : both) {
    const double iou = double(n) / (nt[key.first] + nd[key.second] - n);
    if (iou < 0.5 || (deq(nt[key.first]) < 20 && deq(nd[key.second]) < 20)) continue;
    ++s.match;
    s.deq_err.push_back(deq(nd[key.second]) / deq(nt[key.first]) - 1);
  }
}

// Floors just under what the segmenter reaches on the two held-out tiles (precision 0.769,
// recall 0.657, d_eq error median -2.9 %, count -14.6 %: bench/shape_eval); before it,
// precision 0.53 and recall 0.22 on all six tiles.
TEST(SegmentPacked, HeldOutTilesAgainstHandMasks) {
  Score s;
  for (const char* tile : {"6_P1060355_0", "7_P1060359_3"}) {
    PackedBedSettings st;
    st.remove_border = false;  // the hand masks label the grains the tile's edge cuts, too
    const Segmentation seg = segment_packed(read_image(kTiles / (std::string(tile) + ".jpg")), st);
    score(read_label_image(kTiles / (std::string(tile) + "_mask.png")), seg.labels, s);
    // Labels and particles agree.
    for (const DetectedParticle& p : seg.particles)
      EXPECT_GT(std::count(seg.labels.labels.begin(), seg.labels.labels.end(), p.id), 0);
  }
  std::sort(s.deq_err.begin(), s.deq_err.end());
  const double precision = double(s.match) / s.det, recall = double(s.match) / s.truth;
  const double med = s.deq_err[s.deq_err.size() / 2];
  std::cout << "held-out tiles: precision " << precision << " recall " << recall
            << " d_eq error median " << med << " count " << s.det << " vs hand " << s.truth << "\n";
  EXPECT_GE(precision, 0.75);
  EXPECT_GE(recall, 0.63);
  EXPECT_LT(std::abs(med), 0.05);
  EXPECT_LT(std::abs(double(s.det) / s.truth - 1), 0.16);
}

TEST(SegmentPacked, BadSettingsAndModelAreRefused) {
  const Image img{8, 8, 3, std::vector<std::uint8_t>(8 * 8 * 3, 100)};
  PackedBedSettings st;
  st.marker_probability = 1.5;
  EXPECT_THROW(segment_packed(img, st), std::invalid_argument);
  st = {};
  st.model = "not a forest";
  EXPECT_THROW(segment_packed(img, st), std::invalid_argument);
  EXPECT_THROW(segment_packed(Image{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace shape

// segment_packed() on the held-out tiles of samples/shape/packed_bed (the built-in model is
// trained on tiles 1, 2, 3, 5 only; scripts/train_packed_model.sh), against the hand masks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "shape/image.hpp"
#include "shape/segment.hpp"
#include "shape/segmentation_score.hpp"

namespace shape {
namespace {

namespace fs = std::filesystem;
const fs::path kTiles = fs::path(GANGUE_SOURCE_DIR) / "samples" / "shape" / "packed_bed";

// Floors just under what the segmenter reaches on the two held-out tiles without their ruler
// removed (precision 0.826, recall 0.796, d_eq error median +0.3 %, count -3.6 %, per tile
// within 15 %: bench/shape_eval), and issue 18's targets (precision 0.8, recall 0.6, median
// within 5 %, count per tile within 15 %). Before the forest drew half its interior samples per
// grain: precision 0.943, recall 0.723, count -23.4 % (grains missed); before the weak-border
// merging and the rim test, precision 0.769, recall 0.657; before the pixel classifier,
// precision 0.53 and recall 0.22 on all six tiles.
TEST(SegmentPacked, HeldOutTilesAgainstHandMasks) {
  SegmentationScore s;  // grains of >= 20 px d_eq, one-to-one at IoU >= 0.5
  for (const char* tile : {"6_P1060355_0", "7_P1060359_3"}) {
    PackedBedSettings st;
    st.remove_border = false;  // the hand masks label the grains the tile's edge cuts, too
    const Segmentation seg = segment_packed(read_image(kTiles / (std::string(tile) + ".jpg")), st);
    const SegmentationScore t = score_segmentation(
        read_label_image(kTiles / (std::string(tile) + "_mask.png")), seg.labels);
    EXPECT_LT(std::abs(double(t.detected) / t.truth - 1), 0.15)
        << tile << ": " << t.detected << " found, " << t.truth << " by hand";
    s += t;
    // Labels and particles agree.
    for (const DetectedParticle& p : seg.particles)
      EXPECT_GT(std::count(seg.labels.labels.begin(), seg.labels.labels.end(), p.id), 0);
  }
  std::sort(s.deq_error.begin(), s.deq_error.end());
  const double precision = s.precision(), recall = s.recall();
  const double med = s.deq_error[s.deq_error.size() / 2];
  std::cout << "held-out tiles: precision " << precision << " recall " << recall
            << " d_eq error median " << med << " count " << s.detected << " vs hand " << s.truth
            << "\n";
  EXPECT_GE(precision, 0.80);
  EXPECT_GE(recall, 0.75);
  EXPECT_LT(std::abs(med), 0.03);
  EXPECT_LT(std::abs(double(s.detected) / s.truth - 1), 0.10);
}

TEST(SegmentPacked, BadSettingsAndModelAreRefused) {
  const Image img{8, 8, 3, std::vector<std::uint8_t>(8 * 8 * 3, 100)};
  PackedBedSettings st;
  st.marker_probability = 1.5;
  EXPECT_THROW(segment_packed(img, st), std::invalid_argument);
  for (auto field : {&PackedBedSettings::merge_edge_below, &PackedBedSettings::merge_min_solidity,
                     &PackedBedSettings::min_rim_edge}) {
    st = {};
    st.*field = 1.5;  // each in [0, 1]
    EXPECT_THROW(segment_packed(img, st), std::invalid_argument);
  }
  st = {};
  st.merge_min_contact = -1;
  EXPECT_THROW(segment_packed(img, st), std::invalid_argument);
  st = {};
  st.model = "not a forest";
  EXPECT_THROW(segment_packed(img, st), std::invalid_argument);
  EXPECT_THROW(segment_packed(Image{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace shape

#pragma once
/// \file Scoring a segmentation against a reference label image (e.g. hand masks of packed
/// beds, or the labels/NAME.png that `gangue shape` writes), as grain-segmentation studies
/// report it: grains counted above an equivalent-diameter floor, matched one to one at an
/// IoU threshold, and the equivalent-diameter error of the matches.

#include <map>
#include <utility>
#include <vector>

#include "shape/image.hpp"

namespace shape {

/// Counts and matches of one or more label images (add scores of several tiles with +=).
struct SegmentationScore {
  int truth = 0;                  ///< reference grains with d_eq >= the floor
  int detected = 0;               ///< detected grains with d_eq >= the floor
  int matched = 0;                ///< pairs with IoU >= the threshold, either side above the floor
  std::vector<double> deq_error;  ///< (d_det - d_truth) / d_truth of each match [-]

  SegmentationScore& operator+=(const SegmentationScore& o);
  double precision() const { return detected ? double(matched) / detected : 0.0; }
  double recall() const { return truth ? double(matched) / truth : 0.0; }
};

/// Two label images laid over each other (label 0 = background): the pixel counts every score
/// of one against the other is made of.
struct LabelOverlap {
  std::map<int, long> truth_px;                   ///< pixels of each reference label
  std::map<int, long> detected_px;                ///< pixels of each detected label
  std::map<int, long> truth_covered_px;           ///< of a reference label, pixels in any detection
  std::map<int, long> detected_on_background_px;  ///< of a detected label, pixels on reference 0
  std::map<std::pair<int, int>, long> shared_px;  ///< (reference, detected) -> common pixels
};

/// Counts the pixels of `truth` and `detected` and of every pair that shares pixels.
/// \throws std::invalid_argument when the sizes differ.
LabelOverlap label_overlap(const LabelImage& truth, const LabelImage& detected);

/// Scores `detected` against `truth` (same size; label 0 = background). d_eq = sqrt(4 A / pi)
/// of a label's pixel count A [px]. With min_iou >= 0.5 a grain can match at most one other,
/// so the pairs are one to one by construction.
/// \throws std::invalid_argument when the sizes differ.
SegmentationScore score_segmentation(const LabelImage& truth, const LabelImage& detected,
                                     double min_deq_px = 20.0, double min_iou = 0.5);

}  // namespace shape

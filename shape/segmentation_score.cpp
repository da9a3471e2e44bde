#include "shape/segmentation_score.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace shape {

SegmentationScore& SegmentationScore::operator+=(const SegmentationScore& o) {
  truth += o.truth;
  detected += o.detected;
  matched += o.matched;
  deq_error.insert(deq_error.end(), o.deq_error.begin(), o.deq_error.end());
  return *this;
}

LabelOverlap label_overlap(const LabelImage& truth, const LabelImage& detected) {
  if (truth.width != detected.width || truth.height != detected.height)
    throw std::invalid_argument("label_overlap: reference " + std::to_string(truth.width) + " x " +
                                std::to_string(truth.height) + " px, detection " +
                                std::to_string(detected.width) + " x " +
                                std::to_string(detected.height) + " px; sizes must agree");
  LabelOverlap o;
  for (std::size_t i = 0; i < truth.labels.size(); ++i) {
    const int t = truth.labels[i], d = detected.labels[i];
    if (t > 0) ++o.truth_px[t];
    if (d > 0) ++o.detected_px[d];
    if (d > 0 && t <= 0) ++o.detected_on_background_px[d];
    if (t > 0 && d > 0) ++o.shared_px[{t, d}], ++o.truth_covered_px[t];
  }
  return o;
}

SegmentationScore score_segmentation(const LabelImage& truth, const LabelImage& detected,
                                     double min_deq_px, double min_iou) {
  LabelOverlap o = label_overlap(truth, detected);
  auto& nt = o.truth_px;
  auto& nd = o.detected_px;
  auto deq = [](long n) { return std::sqrt(4.0 * n / std::numbers::pi); };
  SegmentationScore s;
  for (const auto& [t, n] : nt) s.truth += deq(n) >= min_deq_px;
  for (const auto& [d, n] : nd) s.detected += deq(n) >= min_deq_px;
  for (const auto& [key, n] : o.shared_px) {
    const double iou = double(n) / (nt[key.first] + nd[key.second] - n);
    if (iou < min_iou) continue;
    const double dt = deq(nt[key.first]), dd = deq(nd[key.second]);
    if (dt < min_deq_px && dd < min_deq_px) continue;
    ++s.matched;
    s.deq_error.push_back(dd / dt - 1);
  }
  return s;
}

}  // namespace shape

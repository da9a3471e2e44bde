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

SegmentationScore score_segmentation(const LabelImage& truth, const LabelImage& detected,
                                     double min_deq_px, double min_iou) {
  if (truth.width != detected.width || truth.height != detected.height)
    throw std::invalid_argument("score_segmentation: reference " + std::to_string(truth.width) +
                                " x " + std::to_string(truth.height) + " px, detection " +
                                std::to_string(detected.width) + " x " +
                                std::to_string(detected.height) + " px; sizes must agree");
  std::map<int, long> nt, nd;
  std::map<std::pair<int, int>, long> both;
  for (std::size_t i = 0; i < truth.labels.size(); ++i) {
    const int t = truth.labels[i], d = detected.labels[i];
    if (t > 0) ++nt[t];
    if (d > 0) ++nd[d];
    if (t > 0 && d > 0) ++both[{t, d}];
  }
  auto deq = [](long n) { return std::sqrt(4.0 * n / std::numbers::pi); };
  SegmentationScore s;
  for (const auto& [t, n] : nt) s.truth += deq(n) >= min_deq_px;
  for (const auto& [d, n] : nd) s.detected += deq(n) >= min_deq_px;
  for (const auto& [key, n] : both) {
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

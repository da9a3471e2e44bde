#include "shape/synthetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <set>

#include "match_util.hpp"
#include "shape/classify.hpp"
#include "shape/measure.hpp"
#include "shape/segment.hpp"

namespace shape {
namespace {

TEST(Synthetic, ScenesAreDeterministicAndLabelled) {
  SyntheticSettings s;
  const SyntheticScene a = make_synthetic_scene(s, 3), b = make_synthetic_scene(s, 3);
  EXPECT_EQ(a.plan.data, b.plan.data);
  EXPECT_EQ(a.plan_labels.labels, b.plan_labels.labels);
  EXPECT_GE(a.particles.size(), 15u);
  const SyntheticScene r = make_synthetic_scene(s, s.n_scatter_scenes);
  EXPECT_TRUE(r.is_row);
  EXPECT_EQ(r.particles.size(), static_cast<std::size_t>(s.particles_per_row));
  EXPECT_GT(r.side.width, 0);
  EXPECT_THROW(make_synthetic_scene(s, n_synthetic_scenes(s)), std::invalid_argument);
  const std::string csv = synthetic_labels_csv({a}, s.mm_per_px);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(a.particles.size()) + 1);
}

// The floors on a set of >= 500 particles: >= 98 % found, equivalent-diameter error
// < 2 %, classification accuracy >= 90 % with two views. Metrics are printed.
TEST(Synthetic, SegmentationAndClassificationFloors) {
  SyntheticSettings s;  // 13 x ~20 scattered + 32 x 8 in rows: > 500 particles, ~half in rows
  s.n_scatter_scenes = 13;
  s.n_row_scenes = 32;
  int n_truth = 0, n_found = 0, n_det = 0, n_det_matched = 0, n_touching = 0, n_touching_found = 0;
  std::vector<double> deq_err;
  int conf_plan[5][5] = {}, conf_two[5][5] = {};
  int n_two = 0, n_two_ok = 0, n_plan = 0, n_plan_ok = 0, n_sheet_flagged = 0;
  int n_two_ok_rules = 0, n_plan_ok_rules = 0;  // the index rules without the Fourier harmonics
  for (int i = 0; i < n_synthetic_scenes(s); ++i) {
    const SyntheticScene sc = make_synthetic_scene(s, i);
    const Segmentation seg = segment(sc.plan);
    const auto matches = test::match_labels(sc.plan_labels, seg.labels);
    n_det += static_cast<int>(seg.particles.size());
    std::map<int, int> det_index;
    for (std::size_t k = 0; k < seg.particles.size(); ++k)
      det_index[seg.particles[k].id] = static_cast<int>(k);
    std::set<int> used;
    std::vector<ShapeClass> plan_class(sc.particles.size() + 1, ShapeClass::kEllipsoid);
    std::vector<int> det_of_truth(sc.particles.size() + 1, -1);
    for (const auto& m : matches) {
      const SyntheticParticle& t = sc.particles[m.truth - 1];
      ++n_truth;
      if (t.touching) ++n_touching;
      if (m.iou < 0.5 || used.count(m.detection)) continue;
      used.insert(m.detection);
      ++n_found;
      if (t.touching) ++n_touching_found;
      const DetectedParticle& d = seg.particles[det_index[m.detection]];
      det_of_truth[m.truth] = det_index[m.detection];
      const double deq_t = std::sqrt(4 * t.area_px / std::numbers::pi);
      const double deq_d = std::sqrt(4 * d.area_px / std::numbers::pi);
      deq_err.push_back(std::abs(deq_d - deq_t) / deq_t);
      const ParticleMeasurement pm = measure_particle(d);
      const ClassifierInput rules{pm.indices_px.elongation, pm.indices_px.rectangularity,
                                  std::nan(""), std::nan("")};
      ClassifierInput in = rules;
      in.triangularity = pm.complex.minus(2);
      in.squareness = pm.complex.minus(3);
      const Classification c = classify(in);
      ++conf_plan[static_cast<int>(t.shape)][static_cast<int>(c.shape)];
      if (t.shape != ShapeClass::kSheet) {
        ++n_plan;
        n_plan_ok += c.shape == t.shape;
        n_plan_ok_rules += classify(rules).shape == t.shape;
      } else {
        n_sheet_flagged += std::count(c.cannot_tell_apart.begin(), c.cannot_tell_apart.end(),
                                      ShapeClass::kSheet) > 0;
      }
    }
    n_det_matched += static_cast<int>(used.size());
    if (!sc.is_row) continue;
    // Two views: side photo segmented, paired by left-to-right order.
    const Segmentation side = segment(sc.side, side_view_settings({}));
    std::vector<double> px, sx;
    for (const auto& p : seg.particles) px.push_back(p.centroid_px.x());
    std::vector<SideView> sv;
    for (const auto& p : side.particles) {
      sv.push_back(measure_side_view(p.outline_px));
      sx.push_back(sv.back().centroid_x_px);
    }
    if (px.size() != sx.size()) {
      n_two += static_cast<int>(sc.particles.size());  // counted as failures
      continue;
    }
    const std::vector<int> pair = pair_by_x_order(px, sx);
    for (std::size_t t = 1; t <= sc.particles.size(); ++t) {
      ++n_two;
      const int k = det_of_truth[t];
      if (k < 0) continue;
      const SideView& v = sv[pair[k]];
      const ParticleMeasurement pm = measure_particle(seg.particles[k], v.height_px);
      const ClassifierInput rules{pm.indices_px.elongation, pm.indices_px.rectangularity,
                                  pm.indices_px.flatness, v.rectangularity};
      ClassifierInput in = rules;
      in.triangularity = pm.complex.minus(2);
      in.squareness = pm.complex.minus(3);
      const Classification c = classify(in);
      const ShapeClass truth = sc.particles[t - 1].shape;
      ++conf_two[static_cast<int>(truth)][static_cast<int>(c.shape)];
      n_two_ok += c.shape == truth;
      n_two_ok_rules += classify(rules).shape == truth;
    }
  }
  std::sort(deq_err.begin(), deq_err.end());
  double mean_err = 0;
  for (double e : deq_err) mean_err += e;
  mean_err /= deq_err.size();
  const double recall = double(n_found) / n_truth, precision = double(n_det_matched) / n_det;
  const double acc_two = double(n_two_ok) / n_two, acc_plan = double(n_plan_ok) / n_plan;
  std::cout << std::fixed << std::setprecision(4) << "synthetic: " << n_truth << " particles ("
            << n_touching << " in touching pairs), recall " << recall << ", precision " << precision
            << ", touching recall " << double(n_touching_found) / std::max(1, n_touching)
            << "\n  d_eq relative error: mean " << mean_err << ", median "
            << deq_err[deq_err.size() / 2] << ", 95th pct " << deq_err[deq_err.size() * 95 / 100]
            << ", max " << deq_err.back() << "\n  plan view only: accuracy " << acc_plan << " on "
            << n_plan << " non-sheet particles; sheets flagged 'cannot tell apart' "
            << n_sheet_flagged << "\n"
            << "  two views: accuracy " << acc_two << " on " << n_two << " particles\n"
            << "  without the Fourier harmonics: plan view " << double(n_plan_ok_rules) / n_plan
            << ", two views " << double(n_two_ok_rules) / n_two << "\n";
  auto print = [](const char* title, int m[5][5]) {
    std::cout << "  confusion (" << title
              << "), rows truth, columns predicted: ellipsoid cone sheet prism cylinder\n";
    for (int i = 0; i < 5; ++i) {
      std::cout << "    " << std::setw(9) << to_string(static_cast<ShapeClass>(i));
      for (int j = 0; j < 5; ++j) std::cout << std::setw(6) << m[i][j];
      std::cout << "\n";
    }
  };
  print("plan view", conf_plan);
  print("two views", conf_two);
  EXPECT_GE(n_truth, 500);
  EXPECT_GE(recall, 0.98);
  EXPECT_GE(precision, 0.98);
  EXPECT_LT(mean_err, 0.02);
  EXPECT_GE(acc_two, 0.90);
  // Issue 12: the harmonics join the rules without costing accuracy in either setting.
  EXPECT_GE(n_plan_ok, n_plan_ok_rules);
  EXPECT_GE(n_two_ok, n_two_ok_rules);
}

}  // namespace
}  // namespace shape

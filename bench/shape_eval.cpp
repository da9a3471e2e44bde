// shape_eval: prints the figures of issue 18 for the shape stage (not a test).
//   shape_eval [SHARED_PHOTOS_DIR]   (default ../shared/data/photos beside the source tree)
// Sections: bed detection on every photo; more below.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "shape/bed.hpp"
#include "shape/grain_classifier.hpp"
#include "shape/image.hpp"
#include "shape/indices.hpp"
#include "shape/overlay.hpp"
#include "shape/photo_pipeline.hpp"
#include "shape/ruler.hpp"
#include "shape/segment.hpp"
#include "shape/segmentation_score.hpp"
#include "shape/synthetic.hpp"

namespace fs = std::filesystem;
using namespace shape;

namespace {

std::vector<fs::path> images_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    const std::string stem = e.path().stem().string();
    if ((ext == ".jpg" || ext == ".JPG" || ext == ".png") &&
        stem.find("mask") == std::string::npos && stem.find("labels") == std::string::npos &&
        stem.find("-B") == std::string::npos)
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void bed_section(const fs::path& photos) {
  std::printf("== bed detection (--bed auto): packed when spread x texture >= %.2f\n",
              kPackedBedScore);
  auto row = [](const std::string& set, const std::string& name, const Image& img,
                const char* truth) {
    const Segmentation s = segment(img);
    const BedDecision d = detect_bed(s);
    std::printf("%-14.14s %-20.20s spread %.3f texture %.3f score %.3f -> %-8s (truth %s)%s\n",
                set.c_str(), name.c_str(), d.background_spread, d.background_texture, d.score,
                to_string(d.kind).c_str(), truth, to_string(d.kind) == truth ? "" : "  WRONG");
  };
  for (const char* set : {"imagegrains_FH", "segmenteverygrain", "roundness_toolbox_redboard",
                          "pebble_dataset_scans", "synthetic_binary_zheng_hryciw"}) {
    const bool packed =
        std::string(set) == "imagegrains_FH" || std::string(set) == "segmenteverygrain";
    for (const fs::path& p : images_in(photos / set))
      row(set, p.filename().string(), read_image(p), packed ? "packed" : "separate");
  }
  SyntheticSettings ss;
  for (int i = 0; i < n_synthetic_scenes(ss); i += 1)
    row("synthetic", make_synthetic_scene(ss, i).name, make_synthetic_scene(ss, i).plan,
        "separate");
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Why detected grains (>= min_deq_px) found no match at IoU >= 0.5, by where their pixels
// lie in the hand mask: "matrix" (most of it on unlabelled sand or shadow), "part" (most of it
// inside one hand grain it covers less than half of: a grain split in pieces), "merged" (it
// covers half or more of two or more hand grains), "loose" (the rest: an outline too far off).
struct Misses {
  int matrix = 0, part = 0, merged = 0, loose = 0;
};
// Why hand grains (>= min_deq_px) found no match: "missed" (less than half of it inside
// detections), "split" (half or more of it in detections, none with half of it), "merged" (one
// detection holds half or more of it but also more than as much again outside it), "loose".
Misses unmatched_truth(const LabelImage& truth, const LabelImage& det, double min_deq_px) {
  LabelOverlap o = label_overlap(truth, det);
  std::map<int, std::vector<std::pair<int, long>>> by_t;
  for (const auto& [key, n] : o.shared_px) by_t[key.first].push_back({key.second, n});
  Misses m;
  for (const auto& [t, n] : o.truth_px) {
    if (std::sqrt(4.0 * n / std::numbers::pi) < min_deq_px) continue;
    bool matched = false;
    long best = 0;
    int best_d = 0;
    for (const auto& [d, k] : by_t[t]) {
      matched |= double(k) / (o.detected_px[d] + n - k) >= 0.5;
      if (k > best) best = k, best_d = d;
    }
    if (matched) continue;
    if (2 * o.truth_covered_px[t] < n)
      ++m.matrix;
    else if (2 * best < n)
      ++m.part;
    else if (o.detected_px[best_d] - best > best)
      ++m.merged;
    else
      ++m.loose;
  }
  return m;
}
Misses unmatched_detections(const LabelImage& truth, const LabelImage& det, double min_deq_px) {
  LabelOverlap o = label_overlap(truth, det);
  std::map<int, std::vector<std::pair<int, long>>> by_det;
  for (const auto& [key, n] : o.shared_px) by_det[key.second].push_back({key.first, n});
  Misses m;
  for (const auto& [d, n] : o.detected_px) {
    if (std::sqrt(4.0 * n / std::numbers::pi) < min_deq_px) continue;
    bool matched = false;
    long best = 0;
    int best_t = 0, n_covered = 0;
    for (const auto& [t, k] : by_det[d]) {
      matched |= double(k) / (o.truth_px[t] + n - k) >= 0.5;
      if (k > best) best = k, best_t = t;
      n_covered += 2 * k >= o.truth_px[t];
    }
    if (matched) continue;
    if (2 * o.detected_on_background_px[d] >= n)
      ++m.matrix;
    else if (n_covered >= 2)
      ++m.merged;
    else if (2 * best >= n && 2 * best < o.truth_px[best_t])
      ++m.part;
    else
      ++m.loose;
  }
  return m;
}

// The packed-bed tiles go through process_photo(), the code path of
// `gangue shape --bed packed --ruler 1`: the folding rules of tiles 6 and 7 are found and every
// particle touching the ruler's strip is dropped, as the CLI does; the label image scored is the
// one `gangue shape` writes (labels/NAME.png).
void packed_section(const PhotoSettings& base, const std::string& overlay_dir, bool use_ruler,
                    bool cv) {
  const fs::path dir = fs::path(GANGUE_SOURCE_DIR) / "samples" / "shape" / "packed_bed";
  auto held_out = [](const fs::path& p) {
    return p.filename().string()[0] == '6' || p.filename().string()[0] == '7';
  };
  std::printf(
      "\n== packed beds: samples/shape/packed_bed (imagegrains FH tiles), IoU >= 0.5, "
      "grains >= 20 px d_eq; process_photo() as gangue shape --bed packed --ruler 1\n");
  std::printf("   training split 1, 2, 3, 5; held out 6, 7 (scripts/train_packed_model.sh)%s\n",
              cv ? "; --cv: each training tile scored with a forest trained on the other three "
                   "(held-out tiles skipped)"
                 : "");
  // Grains of >= 20 px equivalent diameter, matched one to one at IoU >= 0.5.
  SegmentationScore held, train;
  // Unmatched detections and hand grains of >= 20 px, per group (held-out, train).
  int miss_det[2] = {0, 0}, miss_truth[2] = {0, 0};
  for (const fs::path& p : images_in(dir)) {
    if (cv && held_out(p)) continue;
    const LabelImage truth = read_label_image(dir / (p.stem().string() + "_mask.png"));
    PhotoSettings st = base;
    if (cv) {  // leave this tile out of the forest's training, as the script trains it
      std::vector<Image> photos;
      std::vector<LabelImage> masks;
      for (const fs::path& q : images_in(dir))
        if (!held_out(q) && q != p) {
          photos.push_back(read_image(q));
          masks.push_back(read_label_image(dir / (q.stem().string() + "_mask.png")));
        }
      st.packed.model = train_grain_classifier(photos, masks);
    }
    st.bed = BedKind::kPacked;
    st.packed.remove_border = false;  // the hand masks label the grains the tile's edge cuts, too
    // 1 mm graduation; not found = nothing removed (--no-ruler: the ruler stays in the scene)
    if (use_ruler && !st.ruler) st.ruler = RulerSettings{};
    const PhotoResult r = process_photo(PhotoInput{p, std::nullopt, {}}, st);
    // Hand-masked grains reaching into the ruler's strip: the CLI drops any grain it cuts.
    int truth_in_ruler = 0;
    if (r.ruler) {
      std::vector<bool> seen;
      for (int y = 0; y < truth.height; ++y)
        for (int x = 0; x < truth.width; ++x) {
          const std::int32_t l = truth.labels[static_cast<std::size_t>(y) * truth.width + x];
          if (l <= 0) continue;
          if (seen.size() <= static_cast<std::size_t>(l)) seen.resize(l + 1, false);
          if (!seen[l] && inside_convex_polygon(r.ruler->strip_px, Eigen::Vector2d(x, y))) {
            seen[l] = true;
            ++truth_in_ruler;
          }
        }
    }
    if (!overlay_dir.empty()) {
      // NAME.png: the CLI's overlay; NAME_vs_hand.png: found (green) and hand (magenta).
      std::vector<OverlayItem> items;
      for (const auto& d : particles_from_labels(truth, OutlineMethod::kSubpixel, 3))
        items.push_back({d.outline_px, 0, "", 2});
      for (const auto& q : r.particles) items.push_back({q.outline_px, q.id, "", 0});
      if (r.ruler) items.push_back({r.ruler->strip_px, 0, "", 5});
      for (const auto& [name, img] :
           {std::pair{p.stem().string() + ".png", r.overlay},
            std::pair{p.stem().string() + "_vs_hand.png",
                      draw_overlay(read_image(p), items, p.filename().string())}}) {
        const std::vector<std::uint8_t> png = encode_png(img);
        std::ofstream(fs::path(overlay_dir) / name, std::ios::binary)
            .write(reinterpret_cast<const char*>(png.data()),
                   static_cast<std::streamsize>(png.size()));
      }
    }
    const SegmentationScore t = score_segmentation(truth, r.labels);
    const bool is_held = held_out(p);
    (is_held ? held : train) += t;
    const double pr = t.precision(), rc = t.recall();
    std::printf(
        "%-8s %-18s hand %3d found %3d matched %3d precision %.3f recall %.3f F1 %.3f "
        "d_eq err median %+.3f count err %+.3f",
        is_held ? "held-out" : (cv ? "cv" : "train"), p.filename().string().c_str(), t.truth,
        t.detected, t.matched, pr, rc, pr + rc > 0 ? 2 * pr * rc / (pr + rc) : 0,
        median(t.deq_error), t.truth ? double(t.detected) / t.truth - 1 : 0);
    const Misses mi = unmatched_detections(truth, r.labels, 20.0);
    const Misses mt = unmatched_truth(truth, r.labels, 20.0);
    std::printf(
        "; unmatched: %d matrix, %d part, %d merged, %d loose; hand grains unmatched: %d "
        "missed, %d split, %d merged, %d loose",
        mi.matrix, mi.part, mi.merged, mi.loose, mt.matrix, mt.part, mt.merged, mt.loose);
    miss_det[is_held ? 0 : 1] += mi.matrix + mi.part + mi.merged + mi.loose;
    miss_truth[is_held ? 0 : 1] += mt.matrix + mt.part + mt.merged + mt.loose;
    if (r.ruler)
      std::printf("; ruler %.4f mm/px, %d found and %d hand grains in its strip, dropped",
                  r.ruler->mm_per_px, r.n_removed_ruler, truth_in_ruler);
    else
      std::printf("; no ruler");
    std::printf("\n");
  }
  // score_segmentation() counts a match when either grain reaches 20 px, so a hand grain of
  // >= 20 px matched by a detection just under 20 px adds to `matched` but not to `detected`;
  // "strict" counts only the detections (precision) or hand grains (recall) of >= 20 px.
  int g = 0;
  for (const auto& [name, t] : {std::pair<const char*, const SegmentationScore&>{"held-out", held},
                                {cv ? "cv (leave one tile out)" : "train", train}}) {
    const int k = g++;
    if (t.truth == 0) continue;
    const double pr = t.precision(), rc = t.recall();
    std::printf(
        "%s total: precision %.3f recall %.3f, d_eq err median %+.3f, count %d vs hand %d "
        "(%+.3f); strict precision %.3f recall %.3f\n",
        name, pr, rc, median(t.deq_error), t.detected, t.truth,
        t.truth ? double(t.detected) / t.truth - 1 : 0,
        t.detected ? 1 - double(miss_det[k]) / t.detected : 0, 1 - double(miss_truth[k]) / t.truth);
  }
}

// `img` turned by `deg` about its centre on a 1.45x canvas filled with its corner colour.
Image rotated(const Image& img, double deg) {
  const int w = static_cast<int>(img.width * 1.45), h = static_cast<int>(img.height * 1.45);
  Image out{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  const double c = std::cos(deg * std::numbers::pi / 180),
               sn = std::sin(deg * std::numbers::pi / 180);
  const double cx = (img.width - 1) / 2.0, cy = (img.height - 1) / 2.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x - (w - 1) / 2.0, dy = y - (h - 1) / 2.0;
      const double sx = cx + c * dx + sn * dy, sy = cy - sn * dx + c * dy;
      const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
      const double fx = sx - x0, fy = sy - y0;
      for (int ch = 0; ch < 3; ++ch) {
        auto at = [&](int xx, int yy) -> double {
          if (xx < 0 || yy < 0 || xx >= img.width || yy >= img.height) return img.data[ch];
          return img.data[(static_cast<std::size_t>(yy) * img.width + xx) * 3 + ch];
        };
        const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
                         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
        out.data[(static_cast<std::size_t>(y) * w + x) * 3 + ch] =
            static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
      }
    }
  return out;
}

// Item 6: I (minimum Feret width) of each scanned pebble over 24 turns of 15 deg.
void rotation_section(const fs::path& photos) {
  const fs::path dir = photos / "pebble_dataset_scans";
  if (!fs::exists(dir)) return;
  std::vector<double> si, sr;
  for (const fs::path& p : images_in(dir)) {
    const Image img = read_image(p);
    std::vector<double> wi, wr;
    for (int k = 0; k < 24; ++k) {
      const Segmentation s = segment(rotated(img, 15.0 * k));
      if (s.particles.size() != 1) continue;
      wi.push_back(shape_indices(s.particles[0].outline_px).width);
      wr.push_back(min_area_rect(s.particles[0].outline_px).width);
    }
    if (wi.size() < 2) continue;
    si.push_back(*std::max_element(wi.begin(), wi.end()) / *std::min_element(wi.begin(), wi.end()) -
                 1);
    sr.push_back(*std::max_element(wr.begin(), wr.end()) / *std::min_element(wr.begin(), wr.end()) -
                 1);
  }
  std::printf("\n== size measure: %zu scanned pebbles turned 0..345 deg in 15 deg steps\n",
              si.size());
  std::printf("I (min Feret width) spread max/min-1: median %.4f worst %.4f (target < 0.02)\n",
              median(si), si.empty() ? NAN : *std::max_element(si.begin(), si.end()));
  std::printf("min-area-rectangle short side (before): median %.4f worst %.4f\n", median(sr),
              sr.empty() ? NAN : *std::max_element(sr.begin(), sr.end()));
}

// Separate particles: the synthetic set (as tests/shape/synthetic_test.cpp) with --bed auto.
void separate_section() {
  SyntheticSettings ss;
  ss.n_scatter_scenes = 13;
  ss.n_row_scenes = 32;
  int truth = 0, det = 0, match = 0, packed = 0;
  for (int i = 0; i < n_synthetic_scenes(ss); ++i) {
    const SyntheticScene sc = make_synthetic_scene(ss, i);
    const Segmentation seg = segment(sc.plan);
    packed += detect_bed(seg).kind == BedKind::kPacked;
    // Every particle counts here (no size floor): the synthetic set's own rule.
    const SegmentationScore t = score_segmentation(sc.plan_labels, seg.labels, 0.0);
    truth += t.truth;
    det += static_cast<int>(seg.particles.size());
    match += t.matched;
  }
  std::printf(
      "\n== separate particles: synthetic set, %d particles: recall %.4f precision %.4f; "
      "scenes taken for packed beds by --bed auto: %d of %d\n",
      truth, double(match) / truth, double(match) / det, packed, n_synthetic_scenes(ss));
}

// Item 4: the scale from a ruler, on rendered rulers of known scale (1 mm every period_px)
// and on the Barton Creek photo's GSA scale card (its CM bar of 1 cm blocks).
void ruler_section(const fs::path& photos) {
  std::printf("\n== scale from a ruler (find_ruler): rendered rulers, 1 mm ticks, target 2 %%\n");
  struct Case {
    double angle, period, blur;
  };
  for (const Case c : {Case{0, 8, 1}, Case{15, 8, 1}, Case{30, 8, 1}, Case{45, 8, 1},
                       Case{90, 8, 1}, Case{22, 7.3, 1.8}, Case{60, 5.5, 1.2}}) {
    RulerSceneSettings rs;
    rs.angle_deg = c.angle;
    rs.period_px = c.period;
    rs.blur_sigma_px = c.blur;
    rs.n_ticks = static_cast<int>(560 / c.period);
    const RulerScene sc = make_ruler_scene(rs);
    RulerSettings st;
    try {
      const RulerMatch m = find_ruler(sc.photo, st);
      const double truth = 1 / c.period;
      std::printf(
          "angle %4.0f deg period %5.2f px blur %.1f px: %.5f mm/px (truth %.5f) error %+.3f %% "
          "+- %.3f %% (2 sigma), %d ticks%s\n",
          c.angle, c.period, c.blur, m.mm_per_px, truth, 100 * (m.mm_per_px / truth - 1),
          100 * m.mm_per_px_uncertainty / m.mm_per_px, m.n_periods,
          std::abs(m.mm_per_px - truth) <= m.mm_per_px_uncertainty ? "" : "  NOT COVERED");
    } catch (const std::exception& e) {
      std::printf("angle %4.0f deg period %5.2f px: FAILED %s\n", c.angle, c.period, e.what());
    }
  }
  // The folding rules in packed-bed tiles 6 and 7 (mm ticks), against hand readings of
  // their printed cm numbers (good to ~2 %).
  for (const auto& [name, by_hand] :
       {std::pair{"6_P1060355_0.jpg", "0.189-0.191 (cm 6 to 0, 6 to 1)"},
        std::pair{"7_P1060359_3.jpg", "~0.259 (cm 21 to 14)"}}) {
    const fs::path tile = fs::path(GANGUE_SOURCE_DIR) / "samples" / "shape" / "packed_bed" / name;
    try {
      const RulerMatch m = find_ruler(read_image(tile), RulerSettings{});
      std::printf(
          "tile %s folding rule, 1 mm: %.4f +- %.4f mm/px (period %.3f px, %d ticks); by hand "
          "%s mm/px\n",
          name, m.mm_per_px, m.mm_per_px_uncertainty, m.period_px, m.n_periods, by_hand);
    } catch (const std::exception& e) {
      std::printf("tile %s folding rule: %s\n", name, e.what());
    }
  }
  const fs::path barton = photos / "segmenteverygrain" / "barton_creek_image.jpg";
  if (!fs::exists(barton)) return;
  const Image img = read_image(barton);
  // The card's graduations: the 1 mm ticks the ruler finder looks for are not on it; its CM
  // bar alternates 1 cm light and dark blocks (RulerPattern::kBlocks, 5 light blocks). Its IN
  // bar, measured by hand (edges of the same kind two inches apart: 188, 190, 191 px), gives
  // 0.2678 mm/px; segmenteverygrain's CSV implies ~0.283 (inferred, not stated, SOURCES.md).
  for (const bool blocks : {false, true}) {
    const RulerSettings st = blocks ? gsa_card_settings() : RulerSettings{};
    const char* what = blocks ? "--card gsa: CM bar, 10 mm blocks" : "1 mm ticks";
    try {
      const RulerMatch m = find_ruler(img, st);
      std::printf(
          "barton_creek (GSA card), %s: %.4f +- %.4f mm/px (%d periods, from (%.0f, %.0f) to "
          "(%.0f, %.0f)); its IN bar by hand 0.2678 mm/px: error %+.2f %%\n",
          what, m.mm_per_px, m.mm_per_px_uncertainty, m.n_periods, m.start_px.x(), m.start_px.y(),
          m.end_px.x(), m.end_px.y(), 100 * (m.mm_per_px / 0.2678 - 1));
    } catch (const std::exception& e) {
      std::printf("barton_creek (GSA card), %s: %s\n", what, e.what());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path photos = argc > 1
                              ? fs::path(argv[1])
                              : fs::path(GANGUE_SOURCE_DIR) / ".." / "shared" / "data" / "photos";
  // Options after the photos folder: --set segment.packed.KEY=VALUE (as gangue shape),
  // --overlays DIR (packed-bed overlays written there), --packed-only, --ruler-only,
  // --no-ruler (packed tiles scored without looking for their ruler), --cv (the training tiles
  // only, leave-one-tile-out: each scored with a forest trained on the other three).
  PhotoSettings st;
  std::string overlay_dir;
  bool only_packed = false, use_ruler = true, cv = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc) {
      const std::string kv = argv[++i];
      set_photo_setting(st, kv.substr(0, kv.find('=')), kv.substr(kv.find('=') + 1));
    } else if (a == "--overlays" && i + 1 < argc) {
      overlay_dir = argv[++i];
    } else if (a == "--cv") {
      cv = only_packed = true;
    } else if (a == "--no-ruler") {
      use_ruler = false;
    } else if (a == "--packed-only") {
      only_packed = true;
    } else if (a == "--ruler-only") {
      ruler_section(photos);
      return 0;
    }
  }
  if (!only_packed) bed_section(photos);
  packed_section(st, overlay_dir, use_ruler, cv);
  if (!only_packed) {
    separate_section();
    rotation_section(photos);
    ruler_section(photos);
  }
  return 0;
}

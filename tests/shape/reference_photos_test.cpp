// The chain (segmentation -> indices -> descriptors) on the real photographs of
// ../shared/data/photos, compared particle by particle with reference/ (DEFINITIONS.md).
// Skips when ../shared is absent (the red-board photo is never copied into the project).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <set>

#include "match_util.hpp"
#include "shape/fourier_descriptors.hpp"
#include "shape/image.hpp"
#include "shape/indices.hpp"
#include "shape/segment.hpp"

namespace shape {
namespace {

namespace fs = std::filesystem;
const fs::path kPhotos = fs::exists(fs::path(GANGUE_SHARED_DIR) / "data" / "photos")
                             ? fs::path(GANGUE_SHARED_DIR) / "data" / "photos"
                             : fs::path(GANGUE_SHARED_DIR_WORKTREE) / "data" / "photos";

#define REQUIRE_SHARED(path) \
  if (!fs::exists(path))     \
  GTEST_SKIP() << (path).string() << " absent (../shared not beside the clone)"

double num(const std::map<std::string, std::string>& r, const std::string& k) {
  return std::stod(r.at(k));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

// Same definition on the same label image: OpenCV pixel-centre contour of each reference
// label -> our descriptors must agree to DEFINITIONS.md's 1e-4 (Fourier) and 1e-6 (OpenCV).
TEST(ReferencePhotos, RedBoardDescriptorsOnReferenceLabels) {
  const fs::path labels = kPhotos / "reference" / "roundness_toolbox_redboard__000_0573_labels.png";
  REQUIRE_SHARED(labels);
  const auto ref =
      test::read_csv((kPhotos / "reference" / "roundness_toolbox_redboard.csv").string());
  const auto ps = particles_from_labels(read_label_image(labels), OutlineMethod::kPixelCentres);
  ASSERT_EQ(ps.size(), 68u);
  ASSERT_EQ(ref.size(), 68u);
  double worst_rfd = 0, worst_cfd = 0, worst_efd = 0;
  for (const auto& r : ref) {
    const int label = std::stoi(r.at("label"));
    const auto it =
        std::find_if(ps.begin(), ps.end(), [&](const auto& p) { return p.id == label; });
    ASSERT_NE(it, ps.end()) << "label " << label;
    EXPECT_NEAR(it->area_px, num(r, "area_cv_px"), 1e-6 * num(r, "area_cv_px")) << label;
    // The CSV keeps 6 significant digits.
    EXPECT_NEAR(perimeter(it->outline_px), num(r, "perim_cv_px"), 2e-6 * num(r, "perim_cv_px"));
    EXPECT_EQ(it->pixel_count, static_cast<int>(num(r, "area_px")));
    const RadialDescriptors rd = radial_descriptors(it->outline_px);
    const ComplexDescriptors cd = complex_descriptors(it->outline_px);
    const EllipticDescriptors ed = elliptic_descriptors(it->outline_px);
    EXPECT_NEAR(rd.mean_radius, num(r, "rfd_r0_px"), 1e-4 * num(r, "rfd_r0_px"));
    for (int m = 1; m <= 10; ++m)
      worst_rfd = std::max(worst_rfd, std::abs(rd.d[m] - num(r, "rfd_D" + std::to_string(m))));
    for (int k = 1; k <= 10; ++k)
      worst_cfd = std::max(worst_cfd, std::abs(cd.minus(k) - num(r, "cfd_m" + std::to_string(k))));
    for (int k = 2; k <= 11; ++k)
      worst_cfd = std::max(worst_cfd, std::abs(cd.plus(k) - num(r, "cfd_p" + std::to_string(k))));
    worst_efd = std::max(worst_efd, std::abs(ed.first_minor_major - num(r, "efd_d1_minor_major")));
    for (int h = 2; h <= 10; ++h)
      worst_efd =
          std::max(worst_efd, std::abs(ed.amplitude[h] - num(r, "efd_amp" + std::to_string(h))));
  }
  std::cout << std::scientific << std::setprecision(2)
            << "red board, reference labels: worst |diff| radial " << worst_rfd << ", complex "
            << worst_cfd << ", elliptic " << worst_efd << std::defaultfloat << "\n";
  EXPECT_LT(worst_rfd, 1e-4);
  EXPECT_LT(worst_cfd, 1e-4);
  EXPECT_LT(worst_efd, 1e-4);
}

// Corner roundness on the reference labels against the 2D Roundness Toolbox's own Wadell
// roundness of the same pebbles (a different corner finder: agreement is statistical).
TEST(ReferencePhotos, RedBoardRoundnessFollowsToolboxWadell) {
  const fs::path labels = kPhotos / "reference" / "roundness_toolbox_redboard__000_0573_labels.png";
  REQUIRE_SHARED(labels);
  const auto cmp = test::read_csv(
      (kPhotos / "reference" / "roundness_toolbox_redboard__compare_with_toolbox_output.csv")
          .string());
  const auto ps = particles_from_labels(read_label_image(labels), OutlineMethod::kSubpixel);
  std::vector<double> ours, tb;
  for (const auto& r : cmp) {
    const int label = std::stoi(r.at("our_label"));
    const auto it =
        std::find_if(ps.begin(), ps.end(), [&](const auto& p) { return p.id == label; });
    if (it == ps.end()) continue;
    ours.push_back(
        corner_roundness(smooth_gaussian(it->outline_px, 0.7), it->inscribed_radius_px).first);
    tb.push_back(num(r, "tb_wadell"));
  }
  ASSERT_EQ(ours.size(), 68u);
  double mo = 0, mt = 0, mad = 0;
  for (std::size_t i = 0; i < ours.size(); ++i)
    mo += ours[i] / ours.size(), mt += tb[i] / tb.size();
  double cov = 0, vo = 0, vt = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    cov += (ours[i] - mo) * (tb[i] - mt);
    vo += (ours[i] - mo) * (ours[i] - mo);
    vt += (tb[i] - mt) * (tb[i] - mt);
    mad += std::abs(ours[i] - tb[i]) / ours.size();
  }
  const double corr = cov / std::sqrt(vo * vt);
  std::cout << "red board roundness: ours mean " << mo << ", toolbox Wadell mean " << mt
            << ", correlation " << corr << ", mean |diff| " << mad << "\n";
  EXPECT_GT(corr, 0.6);
  EXPECT_LT(mad, 0.12);
}

// Our own segmentation of the photo: all 68 pebbles, no false detection, area and equivalent
// diameter within 2 % of the reference pixel counts (issue 4, item 5).
//
// One pebble is judged against both independent measurements instead: where the reference
// (redness threshold) and the 2D Roundness Toolbox disagree on the area by far more than their
// usual offset, the reference is wrong. That is label 31, an orange pebble whose reddish rim the
// redness threshold cuts off (reference 4508 px, toolbox 5038 px); our outline follows its
// visible edge, so there it must lie between the two.
TEST(ReferencePhotos, RedBoardSegmentationFindsAll68) {
  const fs::path photo = kPhotos / "roundness_toolbox_redboard" / "000_0573.JPG";
  REQUIRE_SHARED(photo);
  const auto ref =
      test::read_csv((kPhotos / "reference" / "roundness_toolbox_redboard.csv").string());
  const auto cmp = test::read_csv(
      (kPhotos / "reference" / "roundness_toolbox_redboard__compare_with_toolbox_output.csv")
          .string());
  std::map<int, double> toolbox_area;
  std::vector<double> ref_vs_toolbox;
  for (const auto& r : cmp) {
    toolbox_area[std::stoi(r.at("our_label"))] = num(r, "tb_area");
    ref_vs_toolbox.push_back(num(r, "our_area") / num(r, "tb_area") - 1);
  }
  const double usual_offset = median(ref_vs_toolbox);  // about -1.7 %
  const Segmentation s = segment(read_image(photo));
  EXPECT_EQ(s.colour_space, ColourSpace::kBackgroundHue);
  std::vector<bool> used(s.particles.size(), false);
  std::vector<double> area_err, deq_err, d2_err, d3_err, sol_err;
  int found = 0, n_disputed = 0;
  for (const auto& r : ref) {
    const Eigen::Vector2d c(num(r, "cx_px"), num(r, "cy_px"));
    int best = -1;
    double bd = 1e9;
    for (std::size_t k = 0; k < s.particles.size(); ++k) {
      const double d = (s.particles[k].centroid_px - c).norm();
      if (d < bd) bd = d, best = static_cast<int>(k);
    }
    if (best < 0 || bd > 5 || used[best]) continue;
    used[best] = true;
    ++found;
    const DetectedParticle& p = s.particles[best];
    const int label = std::stoi(r.at("label"));
    const double a_ref = num(r, "area_px");
    ASSERT_TRUE(toolbox_area.count(label)) << label;
    const double a_tb = toolbox_area[label];
    if (std::abs(a_ref / a_tb - 1 - usual_offset) > 0.05) {
      ++n_disputed;
      std::cout << std::setprecision(6) << "red board pebble " << label << ": reference " << a_ref
                << " px, toolbox " << a_tb << " px, ours " << p.area_px << " px\n";
      EXPECT_GT(p.area_px, 1.02 * a_ref) << "pebble " << label;
      EXPECT_LT(p.area_px, 1.02 * a_tb) << "pebble " << label;
      continue;
    }
    area_err.push_back((p.area_px - a_ref) / a_ref);
    deq_err.push_back(std::sqrt(p.area_px / a_ref) - 1);
    EXPECT_LT(std::abs(area_err.back()), 0.02) << "pebble " << label;
    EXPECT_LT(std::abs(deq_err.back()), 0.02) << "pebble " << label;
    const ShapeIndices ix = shape_indices(p.outline_px, {}, p.inscribed_radius_px);
    const RadialDescriptors rd = radial_descriptors(p.outline_px);
    d2_err.push_back(rd.d[2] - num(r, "rfd_D2"));
    d3_err.push_back(rd.d[3] - num(r, "rfd_D3"));
    sol_err.push_back(ix.solidity - num(r, "solidity"));
  }
  const int false_det = static_cast<int>(std::count(used.begin(), used.end(), false));
  auto absmax = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  const long within =
      std::count_if(area_err.begin(), area_err.end(), [](double e) { return std::abs(e) < 0.02; });
  std::cout << std::setprecision(3) << "red board, own segmentation: found " << found
            << "/68, false " << false_det << "; " << within << "/" << area_err.size()
            << " undisputed pebbles within 2 % in area"
            << "; area error median " << median(area_err) << " max |" << absmax(area_err)
            << "|; d_eq error median " << median(deq_err) << " max |" << absmax(deq_err)
            << "|; D2 diff median " << median(d2_err) << " max |" << absmax(d2_err) << "|; D3 max |"
            << absmax(d3_err) << "|; solidity max |" << absmax(sol_err) << "|\n";
  EXPECT_EQ(found, 68);
  EXPECT_EQ(false_det, 0);
  EXPECT_EQ(n_disputed, 1);
  EXPECT_EQ(within, 67);
  // Different segmentations of the same pebbles, so not DEFINITIONS.md's same-label 1e-4.
  EXPECT_LT(absmax(d2_err), 0.015);
  EXPECT_LT(absmax(d3_err), 0.015);
  EXPECT_LT(absmax(sol_err), 0.03);
}

// Single pebbles scanned on black: one particle each, area near the reference pixel count.
TEST(ReferencePhotos, PebbleScansOneParticleEach) {
  const fs::path dir = kPhotos / "pebble_dataset_scans";
  REQUIRE_SHARED(dir);
  const auto ref = test::read_csv((kPhotos / "reference" / "pebble_dataset_scans.csv").string());
  int n_one = 0;
  std::vector<double> err;
  for (const auto& r : ref) {
    const Segmentation s = segment(read_image(dir / (r.at("image") + ".png")));
    if (s.particles.size() != 1) continue;
    ++n_one;
    err.push_back(std::abs(s.particles[0].area_px / num(r, "area_px") - 1));
  }
  std::cout << "pebble scans: " << n_one << "/" << ref.size()
            << " with exactly one particle; |area error| median " << median(err) << " max "
            << (err.empty() ? NAN : *std::max_element(err.begin(), err.end())) << "\n";
  EXPECT_EQ(n_one, static_cast<int>(ref.size()));
  EXPECT_LT(median(err), 0.03);
}

// `img` turned by `deg` about its centre on a canvas 1.45 times larger, filled with the colour
// of the photo's corner (bilinear interpolation).
Image rotated(const Image& img, double deg) {
  const int w = static_cast<int>(img.width * 1.45), h = static_cast<int>(img.height * 1.45);
  Image out{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  const double c = std::cos(deg * std::numbers::pi / 180),
               s = std::sin(deg * std::numbers::pi / 180);
  const double cx = (img.width - 1) / 2.0, cy = (img.height - 1) / 2.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x - (w - 1) / 2.0, dy = y - (h - 1) / 2.0;
      const double sx = cx + c * dx + s * dy, sy = cy - s * dx + c * dy;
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

// Issue 18 item 6 on real photos: every 10th of the 40 scanned pebbles (bench/shape_eval does
// all 40) turned by 0, 15, ..., 345 deg; the spread of I (minimum Feret width) over the
// turns, max / min - 1, stays under 2 % for each. The minimum-area rectangle's short side,
// for contrast, is printed.
TEST(ReferencePhotos, PebbleScansIntermediateDimensionStableUnderRotation) {
  const fs::path dir = kPhotos / "pebble_dataset_scans";
  REQUIRE_SHARED(dir);
  std::vector<double> spread_i, spread_rect;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".png" || e.path().stem().string().substr(3) != "000") continue;
    const Image img = read_image(e.path());
    std::vector<double> wi, wr;
    for (int k = 0; k < 24; ++k) {
      const Segmentation s = segment(rotated(img, 15.0 * k));
      ASSERT_EQ(s.particles.size(), 1u) << e.path() << " at " << 15 * k << " deg";
      wi.push_back(shape_indices(s.particles[0].outline_px).width);
      wr.push_back(min_area_rect(s.particles[0].outline_px).width);
    }
    auto spread = [](const std::vector<double>& v) {
      return *std::max_element(v.begin(), v.end()) / *std::min_element(v.begin(), v.end()) - 1;
    };
    spread_i.push_back(spread(wi));
    spread_rect.push_back(spread(wr));
    EXPECT_LT(spread_i.back(), 0.02) << e.path();
  }
  auto mx = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  std::cout << "pebble scans turned in 15 deg steps: I (min Feret) spread median "
            << median(spread_i) << " worst " << mx(spread_i)
            << "; min-area-rectangle short side median " << median(spread_rect) << " worst "
            << mx(spread_rect) << "\n";
}

}  // namespace
}  // namespace shape

#include "shape/segment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace shape {
namespace {

constexpr double kPi = std::numbers::pi;

// A w x h photo of discs (cx, cy, r) rendered with exact area coverage (8x8 supersampling).
Image discs(int w, int h, const std::vector<std::array<double, 3>>& d, std::uint8_t bg,
            std::uint8_t fg) {
  Image img{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3, bg)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int sy = 0; sy < 8; ++sy)
        for (int sx = 0; sx < 8; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / 8, py = y - 0.5 + (sy + 0.5) / 8;
          for (const auto& c : d)
            if (std::hypot(px - c[0], py - c[1]) < c[2]) {
              ++in;
              break;
            }
        }
      const double a = in / 64.0;
      for (int ch = 0; ch < 3; ++ch)
        img.data[(static_cast<std::size_t>(y) * w + x) * 3 + ch] =
            static_cast<std::uint8_t>(std::lround(bg * (1 - a) + fg * a));
    }
  return img;
}

TEST(Segment, DiscAreaOnLightAndDarkBackground) {
  for (auto [bg, fg] : {std::pair<std::uint8_t, std::uint8_t>{220, 60}, {25, 180}}) {
    const Segmentation s = segment(discs(160, 120, {{{70.3, 60.6, 25.0}}}, bg, fg));
    ASSERT_EQ(s.particles.size(), 1u);
    const DetectedParticle& p = s.particles[0];
    EXPECT_NEAR(p.area_px, kPi * 625, 0.005 * kPi * 625);
    EXPECT_NEAR(p.centroid_px.x(), 70.3, 0.05);
    EXPECT_NEAR(p.centroid_px.y(), 60.6, 0.05);
    EXPECT_NEAR(p.inscribed_radius_px, 25, 1.0);
    EXPECT_FALSE(s.board_found);
  }
}

// Discs of their own colours (B, G, R) on a coloured board, rendered with exact coverage.
struct ColouredDisc {
  double cx, cy, r;
  std::array<double, 3> bgr;
};
Image board_of_discs(int w, int h, const std::vector<ColouredDisc>& d,
                     std::array<double, 3> board) {
  Image img{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3, 0)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::array<double, 3> c{0, 0, 0};
      for (int sy = 0; sy < 8; ++sy)
        for (int sx = 0; sx < 8; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / 8, py = y - 0.5 + (sy + 0.5) / 8;
          const ColouredDisc* in = nullptr;
          for (const auto& e : d)
            if (std::hypot(px - e.cx, py - e.cy) < e.r) in = &e;
          for (int ch = 0; ch < 3; ++ch) c[ch] += (in ? in->bgr[ch] : board[ch]) / 64;
        }
      for (int ch = 0; ch < 3; ++ch)
        img.data[(static_cast<std::size_t>(y) * w + x) * 3 + ch] =
            static_cast<std::uint8_t>(std::lround(c[ch]));
    }
  return img;
}

// On a red board the contrast is the board's hue. Dark and light grey pebbles (the red
// board's span both) get their edge at half coverage alike, within 0.3 % in area, where the
// L*a*b* distance misses by -0.9 % (dark) and +0.3 % (light). A tinted pebble has its own
// contrast: bluish (more hue deficit) comes out ~1 % large, one sharing part of the board's
// hue (yellowish on red) ~2.5 % small, the limit of one global threshold (L*a*b*: < 1 %).
TEST(Segment, ColouredBoardGreyParticlesEdgeAtHalfCoverage) {
  const std::array<double, 3> dark{95, 85, 75}, light{215, 205, 190}, bluish{200, 170, 140},
      yellowish{110, 150, 165};
  const std::array<std::array<double, 3>, 4> colours{{dark, light, bluish, yellowish}};
  std::vector<ColouredDisc> d;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j)
      d.push_back({50.0 + 62 * i + 0.3 * j, 50.0 + 62 * j + 0.2 * i, 20.0 + i + 0.5 * j,
                   colours[(i + 2 * j) % 4]});
  const std::array<double, 3> board{98, 63, 183};
  const Segmentation s = segment(board_of_discs(300, 175, d, board));
  EXPECT_EQ(s.colour_space, ColourSpace::kBackgroundHue);
  ASSERT_EQ(s.particles.size(), d.size());
  double worst_grey = 0, worst_tinted = 0;
  for (const auto& e : d) {
    const Eigen::Vector2d c(e.cx, e.cy);
    const auto it = std::min_element(s.particles.begin(), s.particles.end(), [&](auto& a, auto& b) {
      return (a.centroid_px - c).norm() < (b.centroid_px - c).norm();
    });
    const double err = std::abs(it->area_px / (kPi * e.r * e.r) - 1);
    double& worst = (e.bgr == dark || e.bgr == light) ? worst_grey : worst_tinted;
    worst = std::max(worst, err);
  }
  EXPECT_LT(worst_grey, 0.003);
  EXPECT_LT(worst_tinted, 0.03);
  // Grey backgrounds keep L*a*b* (lightness carries their contrast).
  EXPECT_EQ(segment(discs(160, 120, {{{70.3, 60.6, 25.0}}}, 220, 60)).colour_space,
            ColourSpace::kLab);
}

// A packed bed: smooth grains of different greys touching each other in a rough matrix
// (uniform noise). Watershed regions with sharp outlines are kept, matrix patches are not.
// Grains of the matrix's own grey (100..180) take in matrix pixels along their edge (the
// colour watershed floods by similarity): up to +30 % in area here.
TEST(Segment, PackedBedFindsTouchingGrainsInARoughMatrix) {
  const int w = 200, h = 200;
  std::vector<std::array<double, 3>> grains;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) grains.push_back({50.0 + 48 * i, 50.0 + 48 * j + (i % 2) * 6, 24});
  Image img{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3, 0)};
  std::uint32_t rng = 12345;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      rng = rng * 1664525u + 1013904223u;
      double v = 100 + 80.0 * (rng >> 24) / 255.0;  // matrix: 100..180, rough
      for (std::size_t k = 0; k < grains.size(); ++k)
        if (std::hypot(x - grains[k][0], y - grains[k][1]) < grains[k][2])
          v = 60 + 20.0 * k;  // grains: smooth, each its own grey
      for (int ch = 0; ch < 3; ++ch)
        img.data[(static_cast<std::size_t>(y) * w + x) * 3 + ch] = static_cast<std::uint8_t>(v);
    }
  const Segmentation s = segment_packed(img);
  int found = 0;
  for (const auto& g : grains)
    for (const auto& p : s.particles)
      if ((p.centroid_px - Eigen::Vector2d(g[0], g[1])).norm() < 3 &&
          p.area_px > 0.9 * kPi * g[2] * g[2] && p.area_px < 1.35 * kPi * g[2] * g[2])
        ++found;
  // The pixel classifier is trained on real gravel (samples/shape/packed_bed), not on flat
  // discs: 6 of these 9 come out within the area window (the held-out real tiles are the
  // figure that counts, segment_packed_test.cpp). 14 particles: since min_mean_interior is
  // 0.38 (was 0.45, 9 particles), 5 patches of the uniform noise pass as grains; the real
  // tiles' matrix does not (bench/shape_eval: 1 on each held-out tile).
  EXPECT_GE(found, 6);
  EXPECT_LE(s.particles.size(), grains.size() + 5);
  PackedBedSettings bad;
  bad.min_mean_interior = -1;
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

TEST(Segment, SplitsTouchingPairAndKeepsSingles) {
  // Two discs just touching (distance = r1 + r2) and one apart.
  const Segmentation s = segment(
      discs(260, 140, {{{60, 70, 30}}, {{60 + 30 + 18, 70, 18}}, {{200, 70, 22}}}, 210, 70));
  ASSERT_EQ(s.particles.size(), 3u);
  EXPECT_EQ(s.n_split, 1);
  std::vector<double> r;
  for (const auto& p : s.particles) r.push_back(std::sqrt(p.area_px / kPi));
  std::sort(r.begin(), r.end());
  EXPECT_NEAR(r[0], 18, 0.5);
  EXPECT_NEAR(r[1], 22, 0.3);
  EXPECT_NEAR(r[2], 30, 0.5);
}

TEST(Segment, DoesNotSplitAnElongatedParticle) {
  // A 3:1 capsule: a plateau ridge of distance maxima must stay one particle.
  std::vector<std::array<double, 3>> caps;
  for (double x = 50; x <= 150; x += 2) caps.push_back({x, 60, 20});
  const Segmentation s = segment(discs(200, 120, caps, 210, 70));
  EXPECT_EQ(s.particles.size(), 1u);
}

TEST(Segment, RemovesBorderParticlesAndSpecks) {
  const Segmentation s =
      segment(discs(200, 120, {{{5, 60, 20}}, {{100, 60, 25}}, {{170, 30, 3}}}, 210, 70));
  ASSERT_EQ(s.particles.size(), 1u);
  EXPECT_NEAR(s.particles[0].centroid_px.x(), 100, 0.1);
  EXPECT_EQ(s.n_removed_border, 1);
  EXPECT_GE(s.n_removed_small, 1);
}

TEST(Segment, EmptyPhotoHasNoParticles) {
  Image img{100, 80, 3, std::vector<std::uint8_t>(100 * 80 * 3, 128)};
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = static_cast<std::uint8_t>(128 + (i * 7919 % 5));
  EXPECT_TRUE(segment(img).particles.empty());
}

TEST(Segment, RejectsBadSettingsAndEmptyImage) {
  SegmentSettings s;
  s.split_neck_ratio = 1.5;
  EXPECT_THROW(validate(s), std::invalid_argument);
  EXPECT_THROW(segment(Image{}), std::invalid_argument);
}

TEST(Segment, ParticlesFromLabelsPixelCentreContour) {
  LabelImage l{10, 10, std::vector<std::int32_t>(100, 0)};
  for (int y = 2; y < 6; ++y)
    for (int x = 3; x < 8; ++x) l.labels[y * 10 + x] = 4;
  const auto ps = particles_from_labels(l, OutlineMethod::kPixelCentres);
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].id, 4);
  EXPECT_EQ(ps[0].pixel_count, 20);
  EXPECT_NEAR(ps[0].area_px, 4 * 3, 1e-9);  // polygon through pixel centres: (5-1) x (4-1)
  const auto sub = particles_from_labels(l, OutlineMethod::kSubpixel);
  EXPECT_NEAR(sub[0].area_px, 20 - 4 * 0.5 * 0.5 * 0.5, 1e-9);  // corners cut by marching squares
}

}  // namespace
}  // namespace shape

#include "shape/scale.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "shape/segment.hpp"
#include "shape/synthetic.hpp"

namespace shape {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path dir =
      fs::temp_directory_path() /
      ("gangue_scale_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
  }
};

TEST(Scale, SidecarForms) {
  TempDir t;
  EXPECT_FALSE(read_scale_sidecar(t.dir / "a.jpg").has_value());  // none: unscaled
  t.write("a.scale", "mm_per_px = 0.39\n");
  EXPECT_DOUBLE_EQ(*read_scale_sidecar(t.dir / "a.jpg"), 0.39);
  t.write("a.jpg.scale", "0.884");  // <photo>.scale wins over <stem>.scale
  EXPECT_DOUBLE_EQ(*read_scale_sidecar(t.dir / "a.jpg"), 0.884);
  t.write("b.scale", "  mm_per_px=2.5e-1  \n");
  EXPECT_DOUBLE_EQ(*read_scale_sidecar(t.dir / "b.png"), 0.25);
}

TEST(Scale, BadSidecarNamesTheFile) {
  TempDir t;
  for (const std::string text : {"mm_per_px = -1", "mm_per_px = 0", "px_per_mm = 3", "0.39 mm",
                                 "scale: 0.39", "", "mm_per_px = nan"}) {
    t.write("c.scale", text);
    try {
      read_scale_sidecar(t.dir / "c.tif");
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("c.scale"), std::string::npos) << e.what();
    }
  }
}

// --- known-size marker ------------------------------------------------------------------------

namespace marker_tests {

Outline ellipse(double cx, double cy, double a, double b, int n = 256) {
  Outline o(n, 2);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    o(k, 0) = cx + a * std::cos(t);
    o(k, 1) = cy + b * std::sin(t);
  }
  return o;
}

Outline polygon(const std::vector<std::array<double, 2>>& v) {
  Outline o(static_cast<Eigen::Index>(v.size()), 2);
  for (std::size_t k = 0; k < v.size(); ++k) {
    o(static_cast<Eigen::Index>(k), 0) = v[k][0];
    o(static_cast<Eigen::Index>(k), 1) = v[k][1];
  }
  return o;
}

TEST(ScaleMarker, ParsesKindAndSizeAndRefusesTheRest) {
  const ScaleMarker d = parse_scale_marker("disc:24.25");
  EXPECT_EQ(d.kind, ScaleMarker::Kind::kDisc);
  EXPECT_DOUBLE_EQ(d.size_mm, 24.25);
  EXPECT_EQ(parse_scale_marker(" square : 20 mm ").kind, ScaleMarker::Kind::kSquare);
  EXPECT_DOUBLE_EQ(parse_scale_marker("coin:23.25").size_mm, 23.25);
  for (const char* bad :
       {"disc", "disc:", "disc:-3", "disc:0", "disc:2 cm", "hexagon:5", "square:abc", "disc:nan"}) {
    try {
      parse_scale_marker(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("disc:DIAMETER_MM"), std::string::npos) << e.what();
    }
  }
}

// Analytic shapes: a disc scores ~1 as a disc, a square ~1 as a square; neither passes as
// the other, nor does an ellipse of axis ratio 0.8 or a triangle.
TEST(ScaleMarker, LikenessOfAnalyticShapes) {
  const Outline disc = ellipse(0, 0, 40, 40);
  const Outline square = polygon({{0, 0}, {50, 0}, {50, 50}, {0, 50}});
  const Outline oval = ellipse(0, 0, 50, 40);
  const Outline tri = polygon({{0, 0}, {60, 0}, {30, 52}});
  EXPECT_GT(marker_likeness(disc, ScaleMarker::Kind::kDisc), 0.995);
  EXPECT_GT(marker_likeness(square, ScaleMarker::Kind::kSquare), 0.995);
  EXPECT_NEAR(marker_likeness(square, ScaleMarker::Kind::kDisc),
              std::numbers::pi / 4 / std::sqrt(2.0), 0.01);  // circularity x 1/sqrt 2
  EXPECT_LT(marker_likeness(disc, ScaleMarker::Kind::kSquare), 0.8);
  EXPECT_LT(marker_likeness(oval, ScaleMarker::Kind::kDisc), 0.82);
  EXPECT_LT(marker_likeness(tri, ScaleMarker::Kind::kDisc), 0.6);
  EXPECT_LT(marker_likeness(tri, ScaleMarker::Kind::kSquare), 0.6);
}

TEST(ScaleMarker, FindsTheMarkerAndItsScaleOrSaysWhyNot) {
  const std::vector<Outline> set = {ellipse(0, 0, 50, 30),
                                    polygon({{0, 0}, {60, 0}, {60, 60}, {0, 60}}),
                                    ellipse(200, 0, 30, 30), polygon({{0, 0}, {60, 0}, {30, 52}})};
  const MarkerMatch disc = find_scale_marker(set, parse_scale_marker("disc:20"));
  EXPECT_EQ(disc.index, 2);
  EXPECT_NEAR(disc.mm_per_px, 20.0 / 60.0, 1e-3 * 20.0 / 60.0);
  const MarkerMatch sq = find_scale_marker(set, parse_scale_marker("square:30"));
  EXPECT_EQ(sq.index, 1);
  EXPECT_NEAR(sq.mm_per_px, 0.5, 1e-9);
  // No disc among grains: the message gives the best likeness.
  try {
    find_scale_marker({ellipse(0, 0, 50, 30), polygon({{0, 0}, {60, 0}, {30, 52}})},
                      parse_scale_marker("disc:20"));
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no outline looks like the disc"), std::string::npos);
  }
  // Two equally good discs: ambiguous, refused.
  EXPECT_THROW(find_scale_marker({ellipse(0, 0, 30, 30), ellipse(100, 0, 20, 20)},
                                 parse_scale_marker("disc:20")),
               std::invalid_argument);
}

// On rendered photographs (the synthetic generator's scatter scenes, with noise, shadows and
// uneven light) with a 80 px disc painted where there is no particle: segmentation then the
// marker search recover the scene's scale to 1 % and pick the painted disc.
TEST(ScaleMarker, RecoversTheScaleOnSyntheticPhotos) {
  SyntheticSettings st;
  st.n_scatter_scenes = 4;
  st.n_row_scenes = 0;
  for (int sc = 0; sc < 4; ++sc) {
    SyntheticScene scene = make_synthetic_scene(st, sc);
    Image& img = scene.plan;
    // A free 100 x 100 px corner region (no label pixel).
    int cx = -1, cy = -1;
    for (int oy : {10, img.height - 110})
      for (int ox : {10, img.width - 110}) {
        if (cx >= 0) break;
        bool free = true;
        for (int y = oy; y < oy + 100 && free; ++y)
          for (int x = ox; x < ox + 100 && free; ++x)
            free = scene.plan_labels.labels[static_cast<std::size_t>(y) * img.width + x] == 0;
        if (free) {
          cx = ox + 50;
          cy = oy + 50;
        }
      }
    ASSERT_GE(cx, 0) << "scene " << sc << " has no free corner";
    const double r = 40, fg = scene.dark_background ? 210 : 45;
    for (int y = cy - 45; y <= cy + 45; ++y)
      for (int x = cx - 45; x <= cx + 45; ++x) {
        int in = 0;
        for (int sy = 0; sy < 8; ++sy)
          for (int sx = 0; sx < 8; ++sx)
            in += std::hypot(x - 0.5 + (sx + 0.5) / 8 - cx, y - 0.5 + (sy + 0.5) / 8 - cy) < r;
        const double a = in / 64.0;
        for (int ch = 0; ch < img.channels; ++ch) {
          std::uint8_t& v =
              img.data[(static_cast<std::size_t>(y) * img.width + x) * img.channels + ch];
          v = static_cast<std::uint8_t>(std::lround(v * (1 - a) + fg * a));
        }
      }
    const Segmentation s = segment(img);
    std::vector<Outline> outlines;
    for (const DetectedParticle& p : s.particles) outlines.push_back(p.outline_px);
    const MarkerMatch m = find_scale_marker(outlines, parse_scale_marker("disc:20"));
    const DetectedParticle& hit = s.particles[static_cast<std::size_t>(m.index)];
    EXPECT_NEAR(hit.centroid_px.x(), cx, 1.0) << "scene " << sc;
    EXPECT_NEAR(hit.centroid_px.y(), cy, 1.0) << "scene " << sc;
    EXPECT_NEAR(m.mm_per_px, 20.0 / 80.0, 0.01 * 20.0 / 80.0) << "scene " << sc;
    EXPECT_GT(m.score - m.runner_up, 0.01) << "scene " << sc;
  }
}

}  // namespace marker_tests

}  // namespace
}  // namespace shape

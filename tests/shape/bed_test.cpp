// --bed auto: the documented test (shape/bed.hpp) on rendered photos, and on the real ones
// of ../shared/data/photos when present.
#include "shape/bed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "shape/synthetic.hpp"

namespace shape {
namespace {

namespace fs = std::filesystem;
const fs::path kPhotos = fs::exists(fs::path(GANGUE_SHARED_DIR) / "data" / "photos")
                             ? fs::path(GANGUE_SHARED_DIR) / "data" / "photos"
                             : fs::path(GANGUE_SHARED_DIR_WORKTREE) / "data" / "photos";

TEST(Bed, NamesRoundTripAndBadNameIsRefused) {
  for (BedKind k : {BedKind::kAuto, BedKind::kSeparate, BedKind::kPacked})
    EXPECT_EQ(bed_kind_from_string(to_string(k)), k);
  EXPECT_EQ(bed_kind_from_string("plain"), BedKind::kSeparate);
  EXPECT_THROW(bed_kind_from_string("gravel"), std::invalid_argument);
}

// A rendered packed bed: a Voronoi mosaic of 14-28 px grains of random grey level, darker
// seams between them and sensor noise; no background anywhere.
Image mosaic(unsigned seed) {
  const int w = 320, h = 240;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 3>> cells;  // x, y, grey
  for (int k = 0; k < 220; ++k) cells.push_back({u(rng) * w, u(rng) * h, 60 + 150 * u(rng)});
  std::normal_distribution<double> noise(0, 4);
  Image img{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double d1 = 1e9, d2 = 1e9, g = 0;
      for (const auto& c : cells) {
        const double d = std::hypot(x - c[0], y - c[1]);
        if (d < d1) {
          d2 = d1;
          d1 = d;
          g = c[2];
        } else if (d < d2) {
          d2 = d;
        }
      }
      const double v = (d2 - d1 < 2.0 ? 0.45 * g : g) + noise(rng);
      for (int ch = 0; ch < 3; ++ch)
        img.data[(static_cast<std::size_t>(y) * w + x) * 3 + ch] =
            static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  return img;
}

TEST(Bed, RenderedScenesAreSeparateAndMosaicsPacked) {
  SyntheticSettings s;
  for (int i : {0, 5, s.n_scatter_scenes + 3}) {
    const BedDecision d = detect_bed(segment(make_synthetic_scene(s, i).plan));
    EXPECT_EQ(d.kind, BedKind::kSeparate) << i << ": " << d.reason;
    EXPECT_LT(d.score, 0.14) << i;
    EXPECT_TRUE(d.automatic);
  }
  for (unsigned seed : {1u, 2u}) {
    const BedDecision d = detect_bed(segment(mosaic(seed)));
    EXPECT_EQ(d.kind, BedKind::kPacked) << d.reason;
    EXPECT_NE(d.reason.find("packed bed"), std::string::npos) << d.reason;
  }
}

// Real photos: the six imagegrains gravel tiles and the two segmenteverygrain beds are
// packed, the red board and the scanned pebbles separate.
TEST(Bed, RealPhotosAreToldApart) {
  if (!fs::exists(kPhotos)) GTEST_SKIP() << kPhotos << " absent (../shared not beside the clone)";
  auto kind = [](const fs::path& p) { return detect_bed(segment(read_image(p))).kind; };
  int n = 0;
  for (const auto& e : fs::directory_iterator(kPhotos / "imagegrains_FH"))
    if (e.path().extension() == ".jpg") {
      EXPECT_EQ(kind(e.path()), BedKind::kPacked) << e.path();
      ++n;
    }
  EXPECT_EQ(n, 6);
  EXPECT_EQ(kind(kPhotos / "segmenteverygrain" / "barton_creek_image.jpg"), BedKind::kPacked);
  EXPECT_EQ(kind(kPhotos / "segmenteverygrain" / "torrey_pines_beach_image.jpg"), BedKind::kPacked);
  EXPECT_EQ(kind(kPhotos / "roundness_toolbox_redboard" / "000_0573.JPG"), BedKind::kSeparate);
  EXPECT_EQ(kind(kPhotos / "pebble_dataset_scans" / "000000.png"), BedKind::kSeparate);
}

}  // namespace
}  // namespace shape

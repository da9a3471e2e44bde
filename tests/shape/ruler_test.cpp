#include "shape/ruler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "shape/image.hpp"
#include "shape/photo_pipeline.hpp"
#include "shape/synthetic.hpp"

namespace shape {
namespace {

namespace fs = std::filesystem;

// Truth: graduation 1 mm every period_px -> 1 / period_px mm/px.
void expect_scale(const RulerSceneSettings& rs, double graduation_mm) {
  const RulerScene sc = make_ruler_scene(rs);
  RulerSettings st;
  st.graduation_mm = graduation_mm;
  const RulerMatch m = find_ruler(sc.photo, st);
  const double truth = graduation_mm / rs.period_px;
  const double err = m.mm_per_px / truth - 1;
  SCOPED_TRACE("angle " + std::to_string(rs.angle_deg) + " deg, period " +
               std::to_string(rs.period_px) + " px, blur " + std::to_string(rs.blur_sigma_px));
  EXPECT_LT(std::abs(err), 0.02) << m.mm_per_px << " vs " << truth;
  EXPECT_LE(std::abs(m.mm_per_px - truth), m.mm_per_px_uncertainty)
      << "uncertainty " << m.mm_per_px_uncertainty << " does not cover the error "
      << m.mm_per_px - truth;
  EXPECT_GE(m.n_periods, 40);
  // The strip lies on the ruler: its centre inside the ruler body.
  const Eigen::Vector2d centre = m.strip_px.colwise().mean().transpose();
  EXPECT_TRUE(inside_convex_polygon(sc.ruler_px, centre));
}

TEST(Ruler, ScaleWithin2PercentAtEveryRotation) {
  for (double angle : {0.0, 15.0, 30.0, 45.0, 90.0}) {
    RulerSceneSettings rs;
    rs.angle_deg = angle;
    expect_scale(rs, 1.0);
  }
}

TEST(Ruler, NonIntegerPeriodBlurredAndCentimetreGraduation) {
  RulerSceneSettings rs;
  rs.period_px = 7.3;
  rs.n_ticks = 80;
  rs.angle_deg = 22;
  rs.blur_sigma_px = 1.8;
  rs.tick_width_px = 1.8;
  expect_scale(rs, 1.0);
  rs.period_px = 13.7;
  rs.n_ticks = 40;
  rs.angle_deg = -37;
  rs.ruler_width_px = 90;
  rs.tick_width_px = 2.5;
  expect_scale(rs, 10.0);  // a folding rule marked in cm: the scale is 10 mm / period
}

TEST(Ruler, NoRulerIsAnErrorNotAScale) {
  RulerSceneSettings rs;
  rs.draw_ruler = false;
  rs.n_grains = 20;
  const RulerScene sc = make_ruler_scene(rs);
  try {
    const RulerMatch m = find_ruler(sc.photo, RulerSettings{});
    ADD_FAILURE() << "made up a scale of " << m.mm_per_px << " mm/px";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no ruler graduation found"), std::string::npos)
        << e.what();
  }
  // A ruler outside the region searched is not found either.
  rs.draw_ruler = true;
  const RulerScene with = make_ruler_scene(rs);
  EXPECT_THROW(find_ruler(with.photo, RulerSettings{}, PixelRect{0, 0, 140, 140}),
               std::invalid_argument);
  EXPECT_NO_THROW(find_ruler(with.photo, RulerSettings{}, PixelRect{100, 250, 700, 200}));
}

TEST(Ruler, SettingsAreChecked) {
  RulerSettings st;
  st.graduation_mm = 0;
  EXPECT_THROW(validate(st), std::invalid_argument);
  st = RulerSettings{};
  st.max_period_px = st.min_period_px;
  EXPECT_THROW(validate(st), std::invalid_argument);
}

TEST(Ruler, PolygonTest) {
  Outline sq(4, 2);
  sq << 0, 0, 10, 0, 10, 10, 0, 10;
  EXPECT_TRUE(inside_convex_polygon(sq, {5, 5}));
  EXPECT_FALSE(inside_convex_polygon(sq, {11, 5}));
  EXPECT_TRUE(inside_convex_polygon(sq.colwise().reverse(), {1, 9}));
}

// Through the photo pipeline: the scale is the ruler's, and neither the ruler nor a piece of
// it is a particle; the grains are.
TEST(Ruler, PipelineTakesTheScaleAndLeavesTheRulerOut) {
  RulerSceneSettings rs;
  rs.angle_deg = 30;
  const RulerScene sc = make_ruler_scene(rs);
  const fs::path file = fs::temp_directory_path() / "gangue_ruler_pipeline_test.png";
  {
    const std::vector<std::uint8_t> png = encode_png(sc.photo);
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  }
  PhotoSettings st;
  st.bed = BedKind::kSeparate;
  st.ruler = RulerSettings{};
  st.ruler->graduation_mm = 1;
  PhotoInput in;
  in.photo = file;
  const PhotoResult r = process_photo(in, st);
  EXPECT_EQ(r.scale_source, ScaleSource::kRuler);
  ASSERT_TRUE(r.ruler.has_value());
  EXPECT_NEAR(r.mm_per_px, 1 / rs.period_px, 0.02 / rs.period_px);
  for (const PhotoParticle& p : r.particles)
    EXPECT_FALSE(inside_convex_polygon(sc.ruler_px, p.centroid_px))
        << "particle " << p.id << " at " << p.centroid_px.transpose() << " is on the ruler";
  // The same photo with the scale given: the ruler comes out as particles (the test has
  // teeth), and all the others are the ones the ruler run keeps.
  PhotoSettings given;
  given.bed = BedKind::kSeparate;
  given.mm_per_px = 1 / rs.period_px;
  const PhotoResult g = process_photo(in, given);
  int on_ruler = 0, off_ruler = 0;
  for (const PhotoParticle& p : g.particles)
    (inside_convex_polygon(sc.ruler_px, p.centroid_px) ? on_ruler : off_ruler)++;
  EXPECT_GT(on_ruler, 0);
  EXPECT_EQ(static_cast<int>(r.particles.size()), off_ruler);
  EXPECT_GE(off_ruler, static_cast<int>(sc.grains.size()) - 2);
  for (std::size_t i = 0; i < r.labels.labels.size(); ++i) {
    const Eigen::Vector2d q(static_cast<double>(i % static_cast<std::size_t>(r.labels.width)),
                            static_cast<double>(i / static_cast<std::size_t>(r.labels.width)));
    if (r.labels.labels[i] && inside_convex_polygon(sc.ruler_px, q)) {
      ADD_FAILURE() << "label " << r.labels.labels[i] << " on the ruler at " << q.transpose();
      break;
    }
  }
  fs::remove(file);
  // Conflicting scales are refused.
  st.mm_per_px = 0.1;
  EXPECT_THROW(validate(st), std::invalid_argument);
  st.mm_per_px = 0;
  st.marker = ScaleMarker{ScaleMarker::Kind::kDisc, 25};
  EXPECT_THROW(validate(st), std::invalid_argument);
}

// A real folding rule: packed-bed tile 6 (samples/, ImageGrains FH) has one along its right
// side, mm ticks. Read by hand off its printed cm numbers (6 to 0 over ~314 px, 6 to 1 over
// ~265 px): 0.189-0.191 mm/px, a reading good to ~2 %.
// A scale card painted over a ruler scene's grains (without its ruler): a pale card, a dark
// bar of 12 blocks of block_px along it, the light blocks inset across (as the GSA card's CM
// bar), centred at (450, 350), turned by angle_deg; 3 x 3 samples a pixel.
Image card_scene(double angle_deg, double block_px) {
  RulerSceneSettings rs;
  rs.draw_ruler = false;
  rs.n_grains = 30;
  Image img = make_ruler_scene(rs).photo;
  const double c = std::cos(angle_deg * M_PI / 180), sn = std::sin(angle_deg * M_PI / 180);
  const double half_len = 6 * block_px, bar_half = 0.75 * block_px, light_half = 0.5 * block_px;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double sum = 0;
      int inside = 0;
      for (int sy = 0; sy < 3; ++sy)
        for (int sx = 0; sx < 3; ++sx) {
          const double dx = x + (sx - 1) / 3.0 - 450, dy = y + (sy - 1) / 3.0 - 350;
          const double u = c * dx + sn * dy, v = -sn * dx + c * dy;
          if (std::abs(u) > half_len + 1.5 * block_px || std::abs(v) > 2.5 * block_px) continue;
          ++inside;
          double g = 225;  // the card
          if (std::abs(u) < half_len && std::abs(v) < bar_half) {
            const int j = static_cast<int>(std::floor((u + half_len) / block_px));
            g = (j % 2 == 0 && std::abs(v) < light_half) ? 235 : 35;
          }
          sum += g;
        }
      if (inside == 0) continue;
      std::uint8_t* px = &img.data[(static_cast<std::size_t>(y) * img.width + x) * 3];
      for (int ch = 0; ch < 3; ++ch)
        px[ch] = static_cast<std::uint8_t>(std::lround((sum + (9 - inside) * px[ch]) / 9));
    }
  return img;
}

TEST(Ruler, ScaleCardBarWithin1PercentAtEveryRotation) {
  RulerSettings st;
  st.pattern = RulerPattern::kBlocks;
  st.graduation_mm = 10;
  st.min_periods = 4;
  for (double angle : {0.0, 20.0, 45.0, 90.0, 133.0})
    for (double block : {18.0, 23.5}) {
      SCOPED_TRACE("angle " + std::to_string(angle) + " deg, block " + std::to_string(block));
      const RulerMatch m = find_ruler(card_scene(angle, block), st);
      const double truth = 10 / block;
      EXPECT_LT(std::abs(m.mm_per_px / truth - 1), 0.01) << m.mm_per_px << " vs " << truth;
      EXPECT_LE(std::abs(m.mm_per_px - truth), m.mm_per_px_uncertainty);
      EXPECT_EQ(m.n_periods, 5);  // 6 light blocks
      EXPECT_TRUE(inside_convex_polygon(m.strip_px, {450, 350}));
    }
}

TEST(Ruler, NoScaleCardIsAnErrorNotAScale) {
  RulerSceneSettings rs;
  rs.draw_ruler = false;
  rs.n_grains = 30;
  RulerSettings st;
  st.pattern = RulerPattern::kBlocks;
  st.graduation_mm = 10;
  st.min_periods = 4;
  try {
    const RulerMatch m = find_ruler(make_ruler_scene(rs).photo, st);
    ADD_FAILURE() << "made up a scale of " << m.mm_per_px << " mm/px";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no bar of light and dark blocks"), std::string::npos)
        << e.what();
  }
}

// The GSA photo scale card in the Barton Creek photo (../shared): its CM bar of 1 cm blocks.
// Independent check: its IN bar by hand, edges of the same kind two inches apart (188, 190 and
// 191 px at x = 365): 50.8 mm / 189.7 px = 0.2678 mm/px.
TEST(Ruler, FindsTheGsaCardsCentimetreBarInBartonCreek) {
  const fs::path shared = fs::exists(fs::path(GANGUE_SHARED_DIR) / "data")
                              ? fs::path(GANGUE_SHARED_DIR)
                              : fs::path(GANGUE_SHARED_DIR_WORKTREE);
  const fs::path photo =
      shared / "data" / "photos" / "segmenteverygrain" / "barton_creek_image.jpg";
  if (!fs::exists(photo))
    GTEST_SKIP() << photo.string() << " absent (../shared not beside the clone)";
  const RulerMatch m = find_ruler(read_image(photo), gsa_card_settings());
  EXPECT_NEAR(m.mm_per_px, 0.2678, 0.2678 * 0.02);
  // The card is left out, and no more: its seal, its IN bar and its "mm" print are inside the
  // strip, the grains 2 cm past its edges are not.
  for (const Eigen::Vector2d& on : {Eigen::Vector2d{280, 820}, Eigen::Vector2d{365, 1060},
                                    Eigen::Vector2d{410, 1340}, Eigen::Vector2d{170, 760}})
    EXPECT_TRUE(inside_convex_polygon(m.strip_px, on)) << on.transpose();
  for (const Eigen::Vector2d& off : {Eigen::Vector2d{80, 1000}, Eigen::Vector2d{530, 1000},
                                     Eigen::Vector2d{300, 650}, Eigen::Vector2d{300, 1480}})
    EXPECT_FALSE(inside_convex_polygon(m.strip_px, off)) << off.transpose();
  EXPECT_EQ(m.n_periods, 4);  // its 5 light blocks
  // The bar: x ~175-200, y ~880-1215 in the 2000 x 1500 photo.
  for (const Eigen::Vector2d& p : {m.start_px, m.end_px}) {
    EXPECT_GT(p.x(), 170);
    EXPECT_LT(p.x(), 205);
    EXPECT_GT(p.y(), 870);
    EXPECT_LT(p.y(), 1225);
  }
}

TEST(Ruler, FindsTheFoldingRuleInPackedTile6) {
  const fs::path tile =
      fs::path(GANGUE_SOURCE_DIR) / "samples" / "shape" / "packed_bed" / "6_P1060355_0.jpg";
  const RulerMatch m = find_ruler(read_image(tile), RulerSettings{});
  EXPECT_NEAR(m.mm_per_px, 0.19, 0.19 * 0.03);
  EXPECT_GE(m.n_periods, 40);
  // The strip lies on the rule (x ~345-437 px in the upper 320 px of the tile).
  for (Eigen::Index i = 0; i < m.strip_px.rows(); ++i) {
    EXPECT_GT(m.strip_px(i, 0), 335);
    EXPECT_LT(m.strip_px(i, 0), 445);
  }
  // The stretch seen along the rule's other edge lies beside this one, not past its end: it is
  // the same leg, and its strip (reaching over the grains right of the rule) is not taken.
  EXPECT_TRUE(m.more_strips_px.empty());
}

// Tile 7 has a folding rule on its right, mm ticks; its cm numbers 21 to 14 span ~270 px by
// hand: ~0.259 mm/px, a reading good to ~2 %.
TEST(Ruler, FindsTheFoldingRuleInPackedTile7) {
  const fs::path tile =
      fs::path(GANGUE_SOURCE_DIR) / "samples" / "shape" / "packed_bed" / "7_P1060359_3.jpg";
  const RulerMatch m = find_ruler(read_image(tile), RulerSettings{});
  EXPECT_NEAR(m.mm_per_px, 0.259, 0.259 * 0.03);
  const Eigen::Vector2d centre = m.strip_px.colwise().mean().transpose();
  EXPECT_GT(centre.x(), 430);  // on the rule, at the tile's right side
  // Past the joint (y ~330 px) the lower leg shows the same graduation: a further strip, on
  // the rule and below the main stretch.
  ASSERT_EQ(m.more_strips_px.size(), 1u);
  const Eigen::Vector2d leg = m.more_strips_px[0].colwise().mean().transpose();
  EXPECT_GT(leg.x(), 430);
  EXPECT_GT(leg.y(), std::max(m.start_px.y(), m.end_px.y()));
}

}  // namespace
}  // namespace shape

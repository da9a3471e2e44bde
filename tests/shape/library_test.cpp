#include "shape/library.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_util.hpp"

namespace shape {
namespace {

TEST(Library, SieveClassesDefaultAndParsed) {
  const SieveClasses s;
  EXPECT_EQ(s.index_of(0.005), 0);
  EXPECT_EQ(s.index_of(0.010), 1);
  EXPECT_EQ(s.index_of(0.0399), 3);
  EXPECT_EQ(s.index_of(0.045), -1);
  EXPECT_EQ(s.name(1), "10-20 mm");
  EXPECT_EQ(s.name(-1), "over 40 mm");
  EXPECT_EQ(s.name(-2), "unscaled");
  const SieveClasses p = parse_sieve_mm("0,5,12.5");
  EXPECT_EQ(p.edges_m.size(), 3u);
  EXPECT_NEAR(p.edges_m[2], 0.0125, 1e-15);
  EXPECT_EQ(p.name(1), "5-12.5 mm");
  EXPECT_THROW(parse_sieve_mm("0,10,5"), std::invalid_argument);
  EXPECT_THROW(parse_sieve_mm("0,ten"), std::invalid_argument);
}

LibraryParticle particle(int size_class, ShapeClass c, double L) {
  LibraryParticle p;
  p.size_class = size_class;
  p.shape = c;
  p.length_m = L;
  p.width_m = 0.5 * L;
  p.thickness_m = 0.3 * L;
  p.elongation = 0.5;
  p.flatness = 0.6;
  p.rectangularity = 0.78;
  p.roundness = 0.6;
  p.outline_m = test::ellipse_outline(L / 2, L / 4, 200, 1.0, 2.0);
  return p;
}

TEST(Library, CountsRatiosMeansAndOutlines) {
  std::vector<LibraryParticle> ps;
  for (int i = 0; i < 3; ++i) ps.push_back(particle(0, ShapeClass::kEllipsoid, 0.008));
  ps.push_back(particle(0, ShapeClass::kCone, 0.006));
  ps.push_back(particle(1, ShapeClass::kEllipsoid, 0.030));
  const Library lib = build_library(ps, SieveClasses{});
  EXPECT_EQ(lib.n_particles, 5);
  EXPECT_NEAR(lib.shape_ratio[0], 0.8, 1e-12);
  EXPECT_NEAR(lib.shape_ratio[1], 0.2, 1e-12);
  EXPECT_TRUE(lib.thickness_known);
  ASSERT_EQ(lib.entries.size(), 3u);
  const LibraryEntry& e = lib.entries[0];
  EXPECT_EQ(e.size_class, "0-10 mm");
  EXPECT_EQ(e.shape, ShapeClass::kEllipsoid);
  EXPECT_EQ(e.count, 3);
  EXPECT_NEAR(e.fraction_of_size_class, 0.75, 1e-12);
  EXPECT_NEAR(e.mean_L_mm, 8, 1e-12);
  // Three identical members: one representative stands for all of them.
  ASSERT_EQ(e.outlines_mm.size(), 1u);
  ASSERT_EQ(e.representatives.size(), 1u);
  EXPECT_NEAR(e.representatives[0].weight, 1.0, 1e-12);
  EXPECT_EQ(e.representatives[0].plan_mm, e.outlines_mm[0]);
  ASSERT_EQ(e.outlines_mm[0].size(), 64u);
  Outline o(64, 2);  // [mm]
  for (int i = 0; i < 64; ++i) o.row(i) << e.outlines_mm[0][i][0], e.outlines_mm[0][i][1];
  EXPECT_NEAR(centroid(o).norm(), 0, 1e-3);                        // centred
  EXPECT_NEAR(o.col(0).maxCoeff() - o.col(0).minCoeff(), 8, 0.1);  // long axis on x
}

TEST(Library, JsonRoundTrip) {
  std::vector<LibraryParticle> ps{particle(2, ShapeClass::kSheet, 0.05)};
  ps[0].thickness_m = std::nan("");
  const Library lib = build_library(ps, SieveClasses{});
  const std::string text = core::library_to_json(lib);
  EXPECT_NE(text.find("\"shape_ratio_order\""), std::string::npos);
  const Library back = core::library_from_json(text);
  EXPECT_EQ(back.n_particles, 1);
  EXPECT_FALSE(back.thickness_known);
  ASSERT_EQ(back.entries.size(), 1u);
  EXPECT_EQ(back.entries[0].shape, ShapeClass::kSheet);
  EXPECT_TRUE(std::isnan(back.entries[0].mean_S_mm));
  EXPECT_NEAR(back.entries[0].mean_L_mm, 50, 1e-9);
  EXPECT_EQ(back.entries[0].outlines_mm, lib.entries[0].outlines_mm);
  EXPECT_EQ(core::library_to_json(back), text);  // byte-stable
  EXPECT_THROW(core::library_from_json("{}"), std::invalid_argument);
  EXPECT_THROW(core::library_from_json("not json"), std::invalid_argument);
}

TEST(Library, RepresentativesSpanTheCellAndCarryTheirSource) {
  // Five ellipsoids: two near the mean, one long (low I/L), one flat, one round in plan.
  std::vector<LibraryParticle> ps;
  const double elong[] = {0.60, 0.61, 0.30, 0.62, 0.95};
  const double flat[] = {0.60, 0.61, 0.60, 0.20, 0.62};
  for (int i = 0; i < 5; ++i) {
    LibraryParticle p = particle(1, ShapeClass::kEllipsoid, 0.015);
    p.elongation = elong[i];
    p.flatness = flat[i];
    p.photo = "plan.png";
    p.id = 10 + i;
    ps.push_back(p);
  }
  std::vector<const LibraryParticle*> members;
  for (const auto& p : ps) members.push_back(&p);
  std::vector<double> w;
  const std::vector<int> chosen = choose_representatives(members, 3, &w);
  ASSERT_EQ(chosen.size(), 3u);
  EXPECT_TRUE(chosen[0] == 0 || chosen[0] == 1) << chosen[0];  // nearest the mean first
  // Then the farthest from those chosen: the flat one (0.40 from the first), then the round
  // one (0.35; the long one is 0.30 from the first).
  EXPECT_EQ(chosen[1], 3);
  EXPECT_EQ(chosen[2], 4);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0], 3.0 / 5, 1e-12);  // itself, its twin and the long one (nearest to it)
  EXPECT_NEAR(w[1], 1.0 / 5, 1e-12);
  EXPECT_NEAR(w[2], 1.0 / 5, 1e-12);
  EXPECT_TRUE(choose_representatives(members, 0).empty());

  // A cone with a side view whose taper points the other way: the library mirrors the side
  // so that plan and side taper together, and keeps the photo, the id and the harmonics.
  LibraryParticle cone = particle(1, ShapeClass::kCone, 0.016);
  cone.photo = "cones.png";
  cone.id = 7;
  cone.outline_m.resize(4, 2);  // image frame [m]: 8 mm wide at x = 0, 2 mm at x = 16 mm
  cone.outline_m << 0, 0, 0.016, 0.003, 0.016, 0.005, 0, 0.008;
  cone.side_outline_m.resize(4, 2);  // 2 mm tall at x = 0, 6 mm at x = 16 mm: the other way
  cone.side_outline_m << 0, 0.002, 0.016, 0, 0.016, 0.006, 0, 0.004;
  const Library lib = build_library({cone}, SieveClasses{});
  ASSERT_EQ(lib.entries.size(), 1u);
  ASSERT_EQ(lib.entries[0].representatives.size(), 1u);
  const core::Representative& r = lib.entries[0].representatives[0];
  EXPECT_EQ(r.photo, "cones.png");
  EXPECT_EQ(r.particle_id, 7);
  EXPECT_GE(r.harmonics, 2);
  EXPECT_NEAR(r.L_mm, 16, 1e-9);
  ASSERT_EQ(r.plan_mm.size(), 64u);
  ASSERT_EQ(r.side_mm.size(), 64u);
  // Where the plan is wide (one end), so is the side.
  auto wide_end_sign = [](const core::OutlineMm& o) {
    double best = -1, x_at = 0;
    for (const auto& p : o)
      if (std::abs(p[1]) > best) best = std::abs(p[1]), x_at = p[0];
    return x_at > 0 ? 1 : -1;
  };
  EXPECT_EQ(wide_end_sign(r.plan_mm), wide_end_sign(r.side_mm));
  double side_height = 0;
  for (const auto& p : r.side_mm) side_height = std::max(side_height, p[1]);
  EXPECT_NEAR(side_height, 3.0, 0.1);  // centred: 6 mm tall at its wide end
  const Library back = core::library_from_json(core::library_to_json(lib));
  ASSERT_EQ(back.entries[0].representatives.size(), 1u);
  EXPECT_EQ(back.entries[0].representatives[0].side_mm, r.side_mm);
  EXPECT_EQ(back.entries[0].representatives[0].harmonics, r.harmonics);
  EXPECT_EQ(core::library_to_json(back), core::library_to_json(lib));
}

}  // namespace
}  // namespace shape

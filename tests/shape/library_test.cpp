#include "shape/library.hpp"

#include <gtest/gtest.h>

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
  ASSERT_EQ(e.outlines_mm.size(), 3u);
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

}  // namespace
}  // namespace shape

#include "core/shape_library.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace core {
namespace {

ShapeLibrary two_cells() {
  ShapeLibrary lib;
  lib.sieve_edges_mm = {0, 10, 12.5, 20};
  lib.n_particles = 5;
  lib.shape_ratio = {0.6, 0, 0.4, 0, 0};
  lib.thickness_known = false;
  LibraryEntry a;
  a.size_class = sieve_class_name(lib.sieve_edges_m(), 1);
  a.shape = ShapeClass::kEllipsoid;
  a.count = 3;
  a.fraction_of_size_class = 0.75;
  a.fraction_of_all = 0.6;
  a.mean_L_mm = 11.123456789012345, a.mean_I_mm = 10.3, a.mean_S_mm = std::nan("");
  a.mean_elongation = 0.83, a.mean_flatness = std::nan(""), a.mean_circularity = 0.9;
  a.mean_solidity = 0.98, a.mean_roundness = 0.7, a.mean_angularity = 0.1;
  a.mean_rectangularity = 0.78;
  a.outlines_mm = {{{0.1, 0.2}, {3.0, 0.0}, {0.0, 2.0 / 3.0}}};
  LibraryEntry b = a;
  b.size_class = "unscaled";
  b.shape = ShapeClass::kSheet;
  b.count = 2;
  b.outlines_mm.clear();
  lib.entries = {a, b};
  lib.notes = {"a note"};
  return lib;
}

TEST(ShapeLibrary, SieveClassNames) {
  const std::vector<double> e{0, 0.010, 0.0125, 0.020};
  EXPECT_EQ(sieve_class_name(e, 0), "0-10 mm");
  EXPECT_EQ(sieve_class_name(e, 1), "10-12.5 mm");
  EXPECT_EQ(sieve_class_name(e, -1), "over 20 mm");
  EXPECT_EQ(sieve_class_name(e, 3), "over 20 mm");
  EXPECT_EQ(sieve_class_name(e, -2), "unscaled");
}

TEST(ShapeLibrary, JsonRoundTripIsExactAndByteStable) {
  const ShapeLibrary lib = two_cells();
  const std::string text = library_to_json(lib);
  const ShapeLibrary back = library_from_json(text, "lib.json");
  EXPECT_EQ(back.sieve_edges_mm, lib.sieve_edges_mm);
  EXPECT_EQ(back.n_particles, 5);
  EXPECT_EQ(back.shape_ratio, lib.shape_ratio);
  EXPECT_FALSE(back.thickness_known);
  ASSERT_EQ(back.entries.size(), 2u);
  EXPECT_EQ(back.entries[0].size_class, "10-12.5 mm");
  EXPECT_EQ(back.entries[0].mean_L_mm, 11.123456789012345);  // exactly, no unit round trip
  EXPECT_TRUE(std::isnan(back.entries[0].mean_S_mm));
  EXPECT_EQ(back.entries[0].outlines_mm, lib.entries[0].outlines_mm);
  EXPECT_EQ(back.entries[1].shape, ShapeClass::kSheet);
  EXPECT_EQ(back.size_index(back.entries[0]), 1);
  EXPECT_EQ(back.size_index(back.entries[1]), -2);
  EXPECT_EQ(back.notes, lib.notes);
  EXPECT_EQ(library_to_json(back), text);
  // The layout: 1-space indent, keys sorted, NaN as null, the class order spelled out.
  EXPECT_NE(text.find("\n \"n_particles\": 5,\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\"mean_S_mm\": null"), std::string::npos);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("schema"), "gangue.shape.library/1");
  EXPECT_EQ(j.at("shape_ratio_order"),
            nlohmann::json({"ellipsoid", "cone", "sheet", "prism", "cylinder"}));
}

TEST(ShapeLibrary, ErrorsNameTheFileAndTheField) {
  auto what = [](const std::string& text) {
    try {
      library_from_json(text, "my/library.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(what("not json").find("my/library.json: not valid JSON"), std::string::npos);
  EXPECT_NE(what("{}").find("my/library.json: schema is not gangue.shape.library/1"),
            std::string::npos);
  nlohmann::json j = nlohmann::json::parse(library_to_json(two_cells()));
  j.erase("n_particles");
  EXPECT_NE(what(j.dump()).find("n_particles"), std::string::npos) << what(j.dump());
  j = nlohmann::json::parse(library_to_json(two_cells()));
  j["classes"][1]["shape"] = "cube";
  const std::string cube = what(j.dump());
  EXPECT_NE(cube.find("classes[1].shape"), std::string::npos) << cube;
  EXPECT_NE(cube.find("'cube'"), std::string::npos) << cube;
  j = nlohmann::json::parse(library_to_json(two_cells()));
  j["shape_ratio"] = {1, 2};
  EXPECT_NE(what(j.dump()).find("expected 5"), std::string::npos);
  EXPECT_THROW(read_library("/nonexistent/library.json"), std::runtime_error);
}

TEST(ShapeLibrary, RepresentativesRoundTripAndOlderFilesWithoutThemRead) {
  ShapeLibrary lib = two_cells();
  Representative r;
  r.photo = "plan 1.png";
  r.particle_id = 12;
  r.harmonics = 9;
  r.weight = 1;
  r.L_mm = 14.5, r.I_mm = 10.25, r.S_mm = std::nan("");
  r.plan_mm = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  lib.entries[0].representatives = {r};
  const std::string text = library_to_json(lib);
  const ShapeLibrary back = library_from_json(text, "lib.json");
  ASSERT_EQ(back.entries[0].representatives.size(), 1u);
  const Representative& b = back.entries[0].representatives[0];
  EXPECT_EQ(b.photo, "plan 1.png");
  EXPECT_EQ(b.particle_id, 12);
  EXPECT_EQ(b.harmonics, 9);
  EXPECT_TRUE(std::isnan(b.S_mm));
  EXPECT_EQ(b.plan_mm, r.plan_mm);
  EXPECT_TRUE(b.side_mm.empty());
  EXPECT_EQ(library_to_json(back), text);
  // A library written before representatives were kept has none, and reads.
  auto j = nlohmann::json::parse(text);
  for (auto& c : j.at("classes")) c.erase("representatives");
  EXPECT_TRUE(library_from_json(j.dump(), "old.json").entries[0].representatives.empty());
  // A bad one names the file and where it is.
  j = nlohmann::json::parse(text);
  j["classes"][0]["representatives"][0]["weight"] = 0;
  try {
    library_from_json(j.dump(), "my/library.json");
    ADD_FAILURE() << "a zero weight was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("my/library.json"), std::string::npos) << w;
    EXPECT_NE(w.find("classes[0].representatives[0]"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace core

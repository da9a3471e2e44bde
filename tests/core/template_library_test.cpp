#include "core/template_library.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace core {
namespace {

TemplateLibrary sample() {
  TemplateLibrary t;
  t.library = "shape/library.json";
  t.shape_ratio = {0.5, 0.5, 0, 0, 0};
  TemplateCell c;
  c.size_class = "10-20 mm";
  c.sieve_lo_mm = 10, c.sieve_hi_mm = 20;
  c.shape = ShapeClass::kCone;
  c.count = 4;
  c.fraction_of_size_class = 0.5;
  c.elongation = 1.6, c.flatness = 0.8;
  TemplateEntry e;
  e.file = "10-20_mm_cone.json";
  e.weight = 0.75;
  e.kind = "outline";
  e.photo = "p.png";
  e.particle_id = 3;
  e.harmonics = 16;
  e.n_spheres = 20;
  e.iou = 0.81;
  c.templates = {e, e};
  c.templates[1].kind = "parametric";
  c.templates[1].photo.clear();
  c.templates[1].particle_id = -1;
  c.templates[1].harmonics = 0;
  t.cells = {c};
  return t;
}

TEST(TemplateLibrary, JsonRoundTrip) {
  const std::string text = template_library_to_json(sample());
  const TemplateLibrary back = template_library_from_json(text, "templates.json");
  EXPECT_EQ(back.library, "shape/library.json");
  EXPECT_EQ(back.shape_ratio, sample().shape_ratio);
  ASSERT_EQ(back.cells.size(), 1u);
  const TemplateCell& c = back.cells[0];
  EXPECT_EQ(c.shape, ShapeClass::kCone);
  EXPECT_EQ(c.sieve_hi_mm, 20);
  EXPECT_EQ(c.elongation, 1.6);
  ASSERT_EQ(c.templates.size(), 2u);
  EXPECT_EQ(c.templates[0].photo, "p.png");
  EXPECT_EQ(c.templates[0].particle_id, 3);
  EXPECT_EQ(c.templates[0].harmonics, 16);
  EXPECT_EQ(c.templates[1].kind, "parametric");
  EXPECT_EQ(c.templates[1].particle_id, -1);
  EXPECT_EQ(template_library_to_json(back), text);
  // The parametric template's source has no photo, particle id or harmonics.
  EXPECT_EQ(text.find("\"photo\""), text.rfind("\"photo\""));
  EXPECT_EQ(text.find("\"harmonics\""), text.rfind("\"harmonics\""));
}

TEST(TemplateLibrary, ErrorsNameTheField) {
  auto what = [](const std::string& text) {
    try {
      template_library_from_json(text, "t.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(what("{}").find("t.json: schema is not gangue.clump.templates/1"), std::string::npos);
  nlohmann::json j = nlohmann::json::parse(template_library_to_json(sample()));
  j["cells"][0]["templates"][1]["weight"] = -1;
  EXPECT_NE(what(j.dump()).find("cells[0].templates[1].weight = -1"), std::string::npos)
      << what(j.dump());
  j = nlohmann::json::parse(template_library_to_json(sample()));
  j["cells"][0].erase("flatness");
  EXPECT_NE(what(j.dump()).find("cells[0]"), std::string::npos);
}

}  // namespace
}  // namespace core

#include "core/clump_template.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace core {
namespace {

ClumpTemplateRecord full() {
  ClumpTemplateRecord t;
  t.name = "pair";
  t.spheres = {{{-0.001, 0, 0}, 0.0015}, {{0.001, 1.0 / 3.0 * 1e-3, 0}, 0.0015}};
  TemplateMassProperties m;
  m.density = 2650;
  m.volume = 2e-8;
  m.mass = 5.3e-5;
  m.inertia = {{{1e-11, 0, 0}, {0, 2e-11, 0}, {0, 0, 3e-11}}};
  m.principal_moments = {1e-11, 2e-11, 3e-11};
  t.mass = m;
  TemplateMetrics q;
  q.n_spheres = 2;
  q.r_min_m = 0.0015, q.r_max_m = 0.0015, q.iou = 0.71, q.hausdorff = 0.2;
  q.voxel_resolution = 150;
  t.metrics = q;
  t.fill = TemplateFill{48, 300, 0.7, 0.01, 0.2, 0.25};
  TemplateSource s;
  s.kind = "parametric";
  s.shape_class = "cone";
  s.dimensions_m = {0.03, 0.02, 0.01};
  s.n_faces = 2000;
  t.source = s;
  return t;
}

TEST(ClumpTemplate, JsonRoundTripIsExactAndByteStable) {
  const ClumpTemplateRecord t = full();
  const std::string text = template_to_json(t);
  const ClumpTemplateRecord back = template_from_json(text, "pair.json");
  EXPECT_EQ(back.name, "pair");
  ASSERT_EQ(back.spheres.size(), 2u);
  EXPECT_EQ(back.spheres[1].center, t.spheres[1].center);  // 17 digits: exact
  EXPECT_EQ(back.spheres[1].radius, 0.0015);
  ASSERT_TRUE(back.mass && back.metrics && back.fill && back.source);
  EXPECT_EQ(back.mass->inertia, t.mass->inertia);
  EXPECT_EQ(back.metrics->iou, 0.71);
  EXPECT_EQ(back.metrics->voxel_resolution, 150);
  EXPECT_EQ(back.fill->candidates, 300);
  EXPECT_EQ(back.source->shape_class, "cone");
  EXPECT_EQ(back.source->dimensions_m, t.source->dimensions_m);
  EXPECT_EQ(template_to_json(back), text);
  // The writer's layout: fixed key order, 2-space indent, r_min/r_max derived.
  EXPECT_EQ(
      text.substr(0, 110),
      "{\n  \"format\": \"gangue-clump-template\",\n  \"version\": 1,\n  \"name\": \"pair\",\n"
      "  \"length_unit\": \"m\",\n  \"spheres\": [\n");
  EXPECT_NE(text.find("\"r_min_over_r_max\": 1.0"), std::string::npos);
  EXPECT_EQ(text.find("\"photo\""), std::string::npos);  // only written when set
}

TEST(ClumpTemplate, OutlineSourceFieldsAreWrittenWhenSet) {
  ClumpTemplateRecord t = full();
  t.source->kind = "outline";
  t.source->photo = "pebble_000500.png";
  t.source->particle_id = 7;
  t.source->harmonics = 12;
  const ClumpTemplateRecord back = template_from_json(template_to_json(t), "t.json");
  EXPECT_EQ(back.source->photo, "pebble_000500.png");
  EXPECT_EQ(back.source->particle_id, 7);
  EXPECT_EQ(back.source->harmonics, 12);
}

TEST(ClumpTemplate, HandWrittenFileInMillimetres) {
  const auto f = std::filesystem::temp_directory_path() / "gangue_core_rod.json";
  std::ofstream(f) << R"({"length_unit": "mm", "spheres": [
      {"center": [-2, 0, 0], "radius": 1}, {"center": [2, 0, 0], "radius": 1}],
      "mass_properties": {"density": 2000, "mass": 1e-5, "center_of_mass": [0, 0, 0],
                          "inertia": [[1, 0, 0], [0, 2, 0], [0, 0, 2]]}})";
  const ClumpTemplateRecord t = read_template_json(f);
  EXPECT_EQ(t.name, "gangue_core_rod");  // the file's stem
  EXPECT_DOUBLE_EQ(t.spheres[1].center[0], 0.002);
  EXPECT_DOUBLE_EQ(t.spheres[1].radius, 0.001);
  ASSERT_TRUE(t.mass);
  EXPECT_DOUBLE_EQ(t.mass->inertia[1][1], 2e-6);  // mm^2 -> m^2
  EXPECT_DOUBLE_EQ(t.mass->volume, 1e-5 / 2000);
  EXPECT_FALSE(t.metrics || t.fill || t.source);
}

TEST(ClumpTemplate, ErrorsNameTheFileAndTheField) {
  auto what = [](const std::string& text) {
    try {
      template_from_json(text, "bad.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(what("{}").find("bad.json: missing field 'spheres'"), std::string::npos);
  EXPECT_NE(what(R"({"spheres": []})").find("spheres: must be a non-empty array"),
            std::string::npos);
  const std::string r = what(R"({"spheres": [{"center": [0,0,0], "radius": -2}]})");
  EXPECT_NE(r.find("spheres[0].radius: = -2"), std::string::npos) << r;
  const std::string c = what(R"({"spheres": [{"center": [0,0], "radius": 1}]})");
  EXPECT_NE(c.find("spheres[0].center: expected [x, y, z]"), std::string::npos) << c;
  const std::string u = what(R"({"length_unit": "furlong", "spheres": []})");
  EXPECT_NE(u.find("length_unit: length unit 'furlong'"), std::string::npos) << u;
  const std::string m =
      what(R"({"spheres": [{"center": [0,0,0], "radius": 1}], "mass_properties": {"density": 1}})");
  EXPECT_NE(m.find("missing field 'mass_properties.mass'"), std::string::npos) << m;
  EXPECT_THROW(read_template_json("/nonexistent/t.json"), std::runtime_error);
}

}  // namespace
}  // namespace core

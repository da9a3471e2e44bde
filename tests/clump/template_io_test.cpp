#include "clump/template_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace clump {
namespace {

ClumpTemplate two_spheres() {
  ClumpTemplate t;
  t.name = "pair";
  t.spheres = {{Eigen::Vector3d(-0.001, 0, 0), 0.0015}, {Eigen::Vector3d(0.001, 0, 0), 0.0015}};
  t.density = 2650;
  t.mass.volume = 2e-8;
  t.mass.mass = 5.3e-5;
  t.mass.inertia = Eigen::Matrix3d::Identity() * 1e-11;
  t.source.kind = "parametric";
  return t;
}

TEST(TemplateIo, JsonHasTheFieldsTheDemReads) {
  const auto j = nlohmann::json::parse(core::template_to_json(to_record(two_spheres())));
  EXPECT_EQ(j["format"], "gangue-clump-template");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["length_unit"], "m");
  ASSERT_EQ(j["spheres"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["spheres"][1]["center"][0].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(j["spheres"][1]["radius"].get<double>(), 0.0015);
  const auto& mp = j["mass_properties"];
  EXPECT_DOUBLE_EQ(mp["density"].get<double>(), 2650);
  EXPECT_DOUBLE_EQ(mp["mass"].get<double>(), 5.3e-5);
  EXPECT_EQ(mp["center_of_mass"].size(), 3u);
  EXPECT_DOUBLE_EQ(mp["inertia"][2][2].get<double>(), 1e-11);
}

TEST(TemplateIo, LiggghtsCsvAndVtkListEverySphere) {
  const ClumpTemplate t = two_spheres();
  std::istringstream lig(template_to_liggghts_spheres(t));
  double x, y, z, r;
  int n = 0;
  while (lig >> x >> y >> z >> r) ++n;
  EXPECT_EQ(n, 2);
  const std::string fix = template_to_liggghts_fix(t, "pair_spheres.txt");
  EXPECT_NE(fix.find("nspheres 2"), std::string::npos);
  EXPECT_NE(fix.find("spheres file pair_spheres.txt"), std::string::npos);
  EXPECT_NE(fix.find("inertia_tensor"), std::string::npos);
  const std::string csv = template_to_csv(t);
  EXPECT_EQ(csv.substr(0, 8), "x,y,z,r\n");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const std::string vtk = template_to_vtk(t);
  EXPECT_NE(vtk.find("POINTS 2 double"), std::string::npos);
  EXPECT_NE(vtk.find("SCALARS radius double 1"), std::string::npos);
  const std::string obj = template_to_obj(t, 1);
  EXPECT_EQ(std::count(obj.begin(), obj.end(), 'o'), 2 + 1);  // "o" lines, plus "# ... icospheres"
}

TEST(TemplateIo, LiggghtsSeedsAreDistinctPrimesAboveTenThousand) {
  const std::vector<long long> p = liggghts_seeds(15485863, 4);
  // 15485863 is the millionth prime; the next ones (OEIS A000040).
  EXPECT_EQ(p, (std::vector<long long>{15485863, 15485867, 15485917, 15485927}));
  EXPECT_EQ(liggghts_seeds(10001, 2), (std::vector<long long>{10007, 10009}));
  EXPECT_THROW(template_to_liggghts_fix(two_spheres(), "f.txt", {1, 15485865, 1}),
               std::invalid_argument);  // 15485865 = 5 x 3097173
  EXPECT_THROW(template_to_liggghts_fix(two_spheres(), "f.txt", {0, 15485863, 1}),
               std::invalid_argument);
}

/// The words of the line of `text` that starts with `prefix`.
std::vector<std::string> line_words(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) {
      std::istringstream ls(line);
      std::vector<std::string> w;
      for (std::string x; ls >> x;) w.push_back(x);
      return w;
    }
  return {};
}

// The set gives each template its own type and seed and weighs them by mass, as LIGGGHTS's
// particledistribution/discrete reads its weights: shares 2 : 1 of masses 1 : 3 g are mass
// fractions 2/5 and 3/5.
TEST(TemplateIo, LiggghtsSetHasUniqueTypesDistinctSeedsAndMassWeights) {
  ClumpTemplate a = two_spheres(), b = two_spheres();
  a.name = "small_cone";
  a.mass.mass = 1e-3;
  a.density = 2700;
  b.name = "large_sheet";
  b.mass.mass = 3e-3;
  b.density = 2700;
  const std::string set = liggghts_template_set(
      {{&a, "small_cone_spheres.txt", 2.0}, {&b, "large_sheet_spheres.txt", 1.0}});
  const auto fa = line_words(set, "fix pts_small_cone ");
  const auto fb = line_words(set, "fix pts_large_sheet ");
  ASSERT_GT(fa.size(), 20u);
  ASSERT_GT(fb.size(), 20u);
  EXPECT_EQ(fa[4], "15485863");
  EXPECT_EQ(fb[4], "15485867");
  auto after = [](const std::vector<std::string>& w, const std::string& key) {
    const auto it = std::find(w.begin(), w.end(), key);
    return it == w.end() || it + 1 == w.end() ? std::string() : *(it + 1);
  };
  EXPECT_EQ(after(fa, "type"), "1");
  EXPECT_EQ(after(fb, "type"), "2");
  EXPECT_EQ(fa[std::find(fa.begin(), fa.end(), "density") - fa.begin() + 2], "2700");
  EXPECT_EQ(after(fa, "file"), "small_cone_spheres.txt");
  const auto pdd = line_words(set, "fix pdd_gangue ");
  ASSERT_EQ(pdd.size(), 10u);
  EXPECT_EQ(pdd[3], "particledistribution/discrete");
  EXPECT_EQ(pdd[4], "15485917");  // the third prime: distinct from both templates'
  EXPECT_EQ(pdd[5], "2");
  EXPECT_EQ(pdd[6], "pts_small_cone");
  EXPECT_NEAR(std::stod(pdd[7]), 0.4, 1e-15);
  EXPECT_EQ(pdd[8], "pts_large_sheet");
  EXPECT_NEAR(std::stod(pdd[9]), 0.6, 1e-15);
  EXPECT_THROW(liggghts_template_set({}), std::invalid_argument);
  EXPECT_THROW(liggghts_template_set({{&a, "a.txt", 0.0}}), std::invalid_argument);
  EXPECT_THROW(liggghts_template_set({{&a, "a.txt", -1.0}}), std::invalid_argument);
}

// EDEM's multi-sphere CSV import: the header x,y,z,r, then one row per sphere, its centre and
// radius in metres; values survive the text exactly (17 significant digits).
TEST(TemplateIo, EdemCsvHasTheDocumentedColumnsInMetres) {
  ClumpTemplate t = two_spheres();
  t.spheres[0].center = Eigen::Vector3d(1.0 / 3.0, -2e-3, 0.1);
  t.spheres[0].radius = 2.0 / 3.0 * 1e-3;
  std::istringstream in(template_to_csv(t));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y,z,r");
  for (const Sphere& s : t.spheres) {
    std::string row;
    ASSERT_TRUE(std::getline(in, row));
    std::vector<double> v;
    std::istringstream rs(row);
    for (std::string cell; std::getline(rs, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 4u) << row;
    EXPECT_EQ(v[0], s.center.x());
    EXPECT_EQ(v[1], s.center.y());
    EXPECT_EQ(v[2], s.center.z());
    EXPECT_EQ(v[3], s.radius);
  }
  std::string rest;
  EXPECT_FALSE(std::getline(in, rest));
}

}  // namespace
}  // namespace clump

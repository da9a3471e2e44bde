#include "clump/template_io.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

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

}  // namespace
}  // namespace clump

#include "pipelines/common/body_template.hpp"

#include <gtest/gtest.h>

#include "dem/inertia.hpp"

namespace pipelines {
namespace {

core::ClumpTemplateRecord pair_record() {
  core::ClumpTemplateRecord r;
  r.name = "pair";
  r.spheres = {{{-0.001, 0, 0}, 0.0015}, {{0.001, 0.0005, 0}, 0.001}};
  core::TemplateMassProperties m;
  m.density = 2650, m.mass = 5e-5, m.volume = 5e-5 / 2650;
  m.center_of_mass = {0, 0.0001, 0};
  m.inertia = {{{1e-11, 2e-13, 0}, {2e-13, 2e-11, 0}, {0, 0, 3e-11}}};
  r.mass = m;
  return r;
}

TEST(BodyTemplate, RecordBecomesTheDemTemplateUnchanged) {
  const dem::BodyTemplate t = to_body_template(pair_record());
  EXPECT_EQ(t.name, "pair");
  ASSERT_EQ(t.radii.size(), 2u);
  EXPECT_EQ(t.centers[1].y, 0.0005);
  EXPECT_EQ(t.radii[0], 0.0015);
  EXPECT_TRUE(t.has_mass_properties);
  EXPECT_EQ(t.mass_density, 2650);
  EXPECT_EQ(t.mass.center_of_mass.y, 0.0001);
  EXPECT_EQ(t.mass.inertia[1], 2e-13);  // row-major (0, 1)
  EXPECT_EQ(t.mass.inertia[8], 3e-11);
  core::ClumpTemplateRecord bare = pair_record();
  bare.mass.reset();
  EXPECT_FALSE(to_body_template(bare).has_mass_properties);  // the DEM integrates the union
}

TEST(BodyTemplate, ScalingScalesMassPropertiesByPowers) {
  dem::BodyTemplate t = to_body_template(pair_record());
  t.mass = dem::sphere_union_mass_properties(t.centers, t.radii, 2700.0);
  const dem::BodyTemplate s = scaled_template(t, 0.01);
  EXPECT_NEAR(s.mass.mass, t.mass.mass * 1e-6, 1e-12 * t.mass.mass);
  EXPECT_NEAR(s.mass.inertia[0], t.mass.inertia[0] * 1e-10, 1e-14 * t.mass.inertia[0]);
  EXPECT_NEAR(s.radii[0], t.radii[0] * 0.01, 1e-15);
  EXPECT_THROW(scaled_template(t, 0), std::invalid_argument);
  const dem::Vec3 e = template_half_extents(t);
  EXPECT_DOUBLE_EQ(e.x, 0.0025);
  EXPECT_DOUBLE_EQ(e.y, 0.0015);
  EXPECT_DOUBLE_EQ(template_bounding_radius(t), 0.0025);
}

}  // namespace
}  // namespace pipelines

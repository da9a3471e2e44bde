#include "pipelines/compress/shape_templates.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dem/inertia.hpp"

namespace pipelines {
namespace {

// Round-ish sections are one row of spheres of diameter <= sqrt(I S) (the section's area), so
// the template spans L and stays within L x I x I, never thinner than the minimum radius.
TEST(ShapeTemplates, EveryClassSpansLAndStaysWithinItsSieveSize) {
  for (int k = 0; k < kShapeClasses; ++k) {
    const ShapeClass c = ShapeClass(k);
    const double L = 0.016, I = 0.010, S = c == ShapeClass::kSheet ? 0.005 : 0.008;
    const dem::BodyTemplate t = make_shape_template(c, L, I, S);
    const dem::Vec3 e = template_half_extents(t);
    EXPECT_NEAR(2 * e.x, L, 1e-9) << shape_name(c);
    EXPECT_LE(2 * e.y, I * (1 + 1e-9)) << shape_name(c);
    EXPECT_LE(2 * e.z, std::sqrt(I * S) * (1 + 1e-9)) << shape_name(c);
    EXPECT_GE(2 * e.z, 0.6 * S) << shape_name(c);
    for (double r : t.radii) EXPECT_GE(r, 0.6 * 0.5 * S * (1 - 1e-12)) << shape_name(c);
  }
}

TEST(ShapeTemplates, SheetIsFlatAndEllipsoidVolumeIsClose) {
  const dem::BodyTemplate sheet = make_shape_template(ShapeClass::kSheet, 0.016, 0.010, 0.005);
  const dem::Vec3 e = template_half_extents(sheet);
  EXPECT_NEAR(2 * e.y, 0.010, 1e-9);  // two rows span the width
  EXPECT_NEAR(2 * e.z, 0.005, 1e-9);
  // A single row of spheres of radius sqrt(t w) keeps the ellipsoid's volume within 25 %.
  const dem::BodyTemplate ell = make_shape_template(ShapeClass::kEllipsoid, 1.4, 1.0, 0.8);
  const double v = dem::sphere_union_mass_properties(ell.centers, ell.radii, 1.0).volume;
  EXPECT_NEAR(v / (M_PI / 6 * 1.4 * 1.0 * 0.8), 1.0, 0.25);
}

TEST(ShapeTemplates, RefusesUnorderedDimensionsAndNamesRoundTrip) {
  EXPECT_THROW(make_shape_template(ShapeClass::kCone, 0.01, 0.02, 0.005), std::invalid_argument);
  for (int k = 0; k < kShapeClasses; ++k)
    EXPECT_EQ(shape_from_name(shape_name(ShapeClass(k))), ShapeClass(k));
  EXPECT_THROW(shape_from_name("cube"), std::invalid_argument);
}

TEST(ShapeTemplates, ScalingScalesMassPropertiesByPowers) {
  dem::BodyTemplate t = make_shape_template(ShapeClass::kPrism, 1.5, 1.0, 0.7);
  t.mass = dem::sphere_union_mass_properties(t.centers, t.radii, 2700.0);
  t.has_mass_properties = true;
  const dem::BodyTemplate s = scaled_template(t, 0.01);
  EXPECT_NEAR(s.mass.mass, t.mass.mass * 1e-6, 1e-12 * t.mass.mass);
  EXPECT_NEAR(s.mass.inertia[0], t.mass.inertia[0] * 1e-10, 1e-14 * t.mass.inertia[0]);
  EXPECT_NEAR(s.radii[0], t.radii[0] * 0.01, 1e-15);
}

}  // namespace
}  // namespace pipelines

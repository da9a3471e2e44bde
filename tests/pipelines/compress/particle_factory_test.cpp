#include "pipelines/compress/particle_factory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include "pipelines/common/body_template.hpp"

namespace pipelines {
namespace {

/// Filled templates are kept here between tests (and runs): the first fill costs ~1 s.
std::filesystem::path test_cache() {
  return std::filesystem::temp_directory_path() / "gangue_test_template_cache";
}

FactorySpec small_spec() {
  FactorySpec s;
  s.fill.cache_dir = test_cache();
  s.target_mass = 0.3;
  s.grading = {0.4, 0.016, {0.004, 0.008, 0.012, 0.016}};
  s.cutoff = 0.006;
  return s;
}

TEST(ParticleFactory, KeepsClassMassFractionsAndTargetMass) {
  const FactorySpec spec = small_spec();
  const ParticleSet ps = make_particles(spec, 7);
  EXPECT_NEAR(ps.mass, spec.target_mass, 0.01 * spec.target_mass);
  ASSERT_EQ(ps.classes.size(), 4u);
  EXPECT_EQ(ps.classes[0].count, 0);  // 0-4 mm: wholly below the cut-off
  // keep_fraction: the 4-8 mm class carries everything below 8 mm (75.79 %).
  EXPECT_NEAR(ps.classes[1].target_mass / spec.target_mass, 0.7579, 1e-3);
  for (std::size_t c = 1; c < 4; ++c) {
    // Each class within half of its smallest particle of its target.
    EXPECT_NEAR(ps.classes[c].mass, ps.classes[c].target_mass, 0.01 * spec.target_mass) << c;
  }
  for (const Particle& p : ps.particles) {
    const ClassStats& c = ps.classes[p.sieve_class];
    EXPECT_GE(p.size, c.lower * (1 - 1e-12));
    EXPECT_LE(p.size, c.upper * (1 + 1e-12));
  }
}

TEST(ParticleFactory, DropPolicyLeavesOutTheFines) {
  FactorySpec spec = small_spec();
  spec.fines = FinesPolicy::kDrop;
  const ParticleSet ps = make_particles(spec, 7);
  const double kept = 1.0 - std::pow(0.006 / 0.016, 0.4);
  EXPECT_NEAR(ps.mass / spec.target_mass, kept, 0.02);
}

TEST(ParticleFactory, RenormalizePolicySharesTheFinesAmongTheResolvedClasses) {
  FactorySpec spec = small_spec();
  spec.fines = FinesPolicy::kRenormalize;
  const ParticleSet ps = make_particles(spec, 7);
  EXPECT_NEAR(ps.mass, spec.target_mass, 0.01 * spec.target_mass);
  // Resolved curve P'(d) = (P(d) - P(6 mm)) / (1 - P(6 mm)), P(d) = (d / 16 mm)^0.4.
  auto passing = [](double d_mm) { return std::pow(d_mm / 16.0, 0.4); };
  auto resolved = [&](double lo, double hi) {
    return (passing(hi) - passing(std::max(lo, 6.0))) / (1.0 - passing(6.0));
  };
  EXPECT_EQ(ps.classes[0].count, 0);
  EXPECT_NEAR(ps.classes[1].target_mass / spec.target_mass, resolved(4, 8), 1e-12);
  EXPECT_NEAR(ps.classes[2].target_mass / spec.target_mass, resolved(8, 12), 1e-12);
  EXPECT_NEAR(ps.classes[3].target_mass / spec.target_mass, resolved(12, 16), 1e-12);
  // Against keep_fraction, 6-8 mm gives up mass to the coarser classes (0.7579 -> 0.2538).
  EXPECT_NEAR(ps.classes[1].target_mass / spec.target_mass, 0.2538, 1e-3);
  for (std::size_t c = 1; c < 4; ++c)
    EXPECT_NEAR(ps.classes[c].mass, ps.classes[c].target_mass, 0.01 * spec.target_mass) << c;
}

TEST(ParticleFactory, FinesBelowTheSphereSizeAreSpheresOfTheirShapesVolume) {
  FactorySpec spec = small_spec();
  const ParticleSet clumps = make_particles(spec, 7);
  spec.sphere_below = 0.007;
  const ParticleSet ps = make_particles(spec, 7);
  // The same draw (sizes, shapes, masses); only the bodies below 7 mm change.
  ASSERT_EQ(ps.particles.size(), clumps.particles.size());
  int spheres = 0;
  for (std::size_t k = 0; k < ps.particles.size(); ++k) {
    const Particle& p = ps.particles[k];
    EXPECT_EQ(p.size, clumps.particles[k].size);
    EXPECT_EQ(p.shape, clumps.particles[k].shape);
    EXPECT_EQ(p.mass, clumps.particles[k].mass);
    const dem::BodyTemplate& t = ps.templates[p.tmpl];
    if (p.size >= 0.007) {
      EXPECT_EQ(t.radii, clumps.templates[clumps.particles[k].tmpl].radii);
      continue;
    }
    ++spheres;
    ASSERT_EQ(t.radii.size(), 1u);
    const double r = t.radii[0];
    EXPECT_NEAR(4.0 / 3.0 * std::acos(-1.0) * r * r * r, p.volume, 1e-12 * p.volume);
    EXPECT_DOUBLE_EQ(t.mass.mass, p.mass);
    EXPECT_NEAR(t.mass.inertia[0], 0.4 * p.mass * r * r, 1e-15);  // a solid sphere
    EXPECT_DOUBLE_EQ(p.length, 2 * r);
  }
  EXPECT_EQ(ps.n_sphere_particles, spheres);
  EXPECT_GT(spheres, 20);
  EXPECT_LT(ps.n_spheres, clumps.n_spheres);
  EXPECT_NEAR(ps.mass, clumps.mass, 1e-12);
}

TEST(ParticleFactory, IsReproducibleAndFollowsTheShapeRatioByNumber) {
  FactorySpec spec = small_spec();
  spec.target_mass = 1.0;
  const ParticleSet a = make_particles(spec, 11), b = make_particles(spec, 11);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t k = 0; k < a.particles.size(); ++k)
    EXPECT_EQ(a.particles[k].size, b.particles[k].size);
  const double n = static_cast<double>(a.particles.size());
  const double ratio[5] = {3, 1.2, 2.3, 1.5, 2};
  for (int k = 0; k < core::kNumShapeClasses; ++k)
    EXPECT_NEAR(a.shape_count[k] / n, ratio[k] / 10.0, 4 * std::sqrt(0.3 * 0.7 / n)) << k;
}

TEST(ParticleFactory, SizesFollowTheTalbolCurveWithinAClass) {
  FactorySpec spec = small_spec();
  spec.target_mass = 3.0;
  spec.shape_ratio = {1, 0, 0, 0, 0};
  const ParticleSet ps = make_particles(spec, 3);
  // Mass passing 7 mm within the 6-8 mm class vs (7^n - 6^n) / (8^n - 6^n).
  double below = 0, total = 0;
  for (const Particle& p : ps.particles) {
    if (p.sieve_class != 1) continue;
    total += p.mass;
    if (p.size < 0.007) below += p.mass;
  }
  const double n = 0.4;
  const double expect =
      (std::pow(7.0, n) - std::pow(6.0, n)) / (std::pow(8.0, n) - std::pow(6.0, n));
  EXPECT_NEAR(below / total, expect, 0.03);
}

TEST(ParticleFactory, RefusesNegativeOrZeroShapeRatios) {
  FactorySpec spec = small_spec();
  spec.shape_ratio = {1, -1, 0, 0, 0};
  EXPECT_THROW(make_particles(spec, 1), std::invalid_argument);
  spec.shape_ratio = {0, 0, 0, 0, 0};
  EXPECT_THROW(make_particles(spec, 1), std::invalid_argument);
}

TEST(ParticleFactory, PlacementHasNoOverlapAndStaysInTheCylinder) {
  FactorySpec spec = small_spec();
  spec.target_mass = 0.1;
  const ParticleSet ps = make_particles(spec, 5);
  const double R = 0.03, H = 0.15;
  const std::vector<Placement> pl = place_particles(ps, R, H, 5);
  std::vector<dem::Vec3> c;
  std::vector<double> r;
  std::vector<int> body;
  for (std::size_t i = 0; i < ps.particles.size(); ++i) {
    const dem::BodyTemplate& t = ps.templates[ps.particles[i].tmpl];
    for (std::size_t s = 0; s < t.radii.size(); ++s) {
      c.push_back(pl[i].position + dem::rotate(pl[i].orientation, t.centers[s]));
      r.push_back(t.radii[s]);
      body.push_back(static_cast<int>(i));
    }
  }
  for (std::size_t a = 0; a < c.size(); ++a) {
    EXPECT_LE(std::hypot(c[a].x, c[a].y) + r[a], R * (1 + 1e-9));
    EXPECT_GE(c[a].z - r[a], -1e-12);
    EXPECT_LE(c[a].z + r[a], H + 1e-12);
    for (std::size_t b = a + 1; b < c.size(); ++b) {
      if (body[a] == body[b]) continue;
      EXPECT_GE(dem::norm(c[a] - c[b]), r[a] + r[b] - 1e-12);
    }
  }
}

// --- the parametric templates (clump/'s surfaces filled with spheres) -----------------------

UnitTemplate parametric_unit(core::ShapeClass c, double elongation, double flatness) {
  TemplateFillSpec fill;
  fill.cache_dir = test_cache();
  return unit_template(parametric_record(c, elongation, flatness, fill, 2700), 2700);
}

TEST(ParticleFactory, ParametricTemplatesHaveTheirClassesShapes) {
  // Same proportions: the prism's triangular section holds about half of the I x S box, the
  // cylinder's ellipse pi/4 of it (less the edge rounding).
  const UnitTemplate prism = parametric_unit(core::ShapeClass::kPrism, 1.5, 0.7);
  const UnitTemplate cyl = parametric_unit(core::ShapeClass::kCylinder, 1.5, 0.7);
  const double box = 1.5 * 1.0 * 0.7;  // L I S at I = 1 m
  std::cout << "volume / (L I S): prism " << prism.tmpl.mass.volume / box << ", cylinder "
            << cyl.tmpl.mass.volume / box << "\n";
  EXPECT_LT(prism.tmpl.mass.volume / box, 0.62);
  EXPECT_GT(cyl.tmpl.mass.volume / box, 0.72);
  EXPECT_NEAR(prism.length, 1.5, 1e-6);
  // The sheet is flat: its spheres span S/I = 0.5 across, not a round section.
  const UnitTemplate sheet = parametric_unit(core::ShapeClass::kSheet, 1.6, 0.5);
  const dem::Vec3 e = template_half_extents(sheet.tmpl);
  EXPECT_NEAR(e.z / e.y, 0.5, 0.08);
  EXPECT_GT(2 * e.y, 0.8);   // I = 1 m (spheres inscribed in the surface)
  EXPECT_LE(2 * e.y, 1.05);  // the refinement lets a sphere protrude a little
  // The cone tapers: its centre of mass (the body origin) lies a quarter of L from the base
  // (3/4 from the apex): its surface reaches 3 times as far on the apex side, its spheres
  // (the tip cut where spheres would be smaller than min_radius_ratio allows) 1.77 times;
  // the ellipsoid, symmetric, is the control.
  auto reach_ratio = [](const UnitTemplate& u) {
    double lo = 0, hi = 0;
    for (std::size_t k = 0; k < u.tmpl.radii.size(); ++k) {
      lo = std::max(lo, u.tmpl.radii[k] - u.tmpl.centers[k].x);
      hi = std::max(hi, u.tmpl.radii[k] + u.tmpl.centers[k].x);
    }
    return std::max(lo, hi) / std::min(lo, hi);
  };
  const UnitTemplate cone = parametric_unit(core::ShapeClass::kCone, 1.6, 0.8);
  const UnitTemplate ell = parametric_unit(core::ShapeClass::kEllipsoid, 1.6, 0.8);
  std::cout << "reach on either side of the centre of mass, larger / smaller: cone "
            << reach_ratio(cone) << ", ellipsoid " << reach_ratio(ell) << "\n";
  EXPECT_GT(reach_ratio(cone), 1.5);
  EXPECT_LT(reach_ratio(ell), 1.15);
  for (const UnitTemplate* u : {&prism, &cyl, &sheet, &cone}) {
    EXPECT_GE(u->tmpl.radii.size(), 6u);
    EXPECT_LE(u->tmpl.radii.size(), 12u);
    EXPECT_TRUE(u->tmpl.has_mass_properties);  // the surface's, not the sphere union's
    double r_max = 0, r_min = 1e9;
    for (double r : u->tmpl.radii) r_max = std::max(r_max, r), r_min = std::min(r_min, r);
    EXPECT_GE(r_min, 0.4 * r_max * (1 - 1e-9));  // min_radius_ratio
  }
}

// shapes.accuracy: each template takes the fewest spheres (up to shapes.spheres) reaching the
// target IoU, so a thin sheet takes many more than an ellipsoid; a different accuracy is a
// different cached template.
TEST(ParticleFactory, AnAccuracyTargetGivesThinSheetsTheSpheresTheyNeed) {
  TemplateFillSpec fill;
  fill.n_spheres = 80;
  fill.accuracy = 0.75;
  fill.cache_dir.clear();
  const core::ClumpTemplateRecord ell =
      parametric_record(core::ShapeClass::kEllipsoid, 1.4, 0.8, fill, 2700);
  const core::ClumpTemplateRecord sheet =
      parametric_record(core::ShapeClass::kSheet, 1.6, 0.2, fill, 2700);
  ASSERT_TRUE(ell.fill && sheet.fill);
  EXPECT_GE(ell.fill->grid_iou, 0.75);
  EXPECT_GE(sheet.fill->grid_iou, 0.75);
  EXPECT_LE(ell.spheres.size(), 12u);
  EXPECT_GT(sheet.spheres.size(), 2 * ell.spheres.size());
  EXPECT_LE(sheet.spheres.size(), 80u);
  fill.accuracy = 0;
  fill.n_spheres = 12;
  const core::ClumpTemplateRecord fixed =
      parametric_record(core::ShapeClass::kSheet, 1.6, 0.2, fill, 2700);
  EXPECT_EQ(fixed.spheres.size(), 12u);
  EXPECT_LT(fixed.fill->grid_iou, 0.6);  // what a fixed count leaves a thin sheet
}

TEST(ParticleFactory, CachedTemplatesAreBitIdenticalToFreshOnes) {
  TemplateFillSpec fill;
  fill.n_spheres = 7;
  const core::ClumpTemplateRecord fresh =
      parametric_record(core::ShapeClass::kEllipsoid, 1.3, 0.8, fill, 2700);
  fill.cache_dir = std::filesystem::temp_directory_path() / "gangue_test_cache_identity";
  std::filesystem::remove_all(fill.cache_dir);
  const auto first = parametric_record(core::ShapeClass::kEllipsoid, 1.3, 0.8, fill, 2700);
  ASSERT_EQ(std::distance(std::filesystem::directory_iterator(fill.cache_dir),
                          std::filesystem::directory_iterator{}),
            1);
  const auto cached = parametric_record(core::ShapeClass::kEllipsoid, 1.3, 0.8, fill, 2700);
  EXPECT_EQ(core::template_to_json(first), core::template_to_json(fresh));
  EXPECT_EQ(core::template_to_json(cached), core::template_to_json(fresh));
  std::filesystem::remove_all(fill.cache_dir);
}

// --- drawing by cell ------------------------------------------------------------------------

/// A measured template: three spheres in a row, named, with its surface's L x I x S.
TemplateChoice rod(const std::string& name, double weight) {
  TemplateChoice t;
  t.name = name;
  t.weight = weight;
  t.record.name = name;
  t.record.spheres = {{{-0.004, 0, 0}, 0.002}, {{0, 0, 0}, 0.0025}, {{0.004, 0, 0}, 0.002}};
  core::TemplateSource src;
  src.kind = "outline";
  src.dimensions_m = {0.013, 0.005, 0.004};
  t.record.source = src;
  return t;
}

FactorySpec two_sieve_library() {
  FactorySpec s;
  s.fill.cache_dir = test_cache();
  s.target_mass = 6.0;
  s.grading = {0.4, 0.030, {0.010, 0.020, 0.030}};
  s.cutoff = 0.010;
  s.shape_ratio = {0, 1, 1, 0, 0};
  MeasuredSieve a;  // 10-20 mm: sheets (two templates, 3:1) and ellipsoids
  a.label = "10-20 mm", a.lo = 0.010, a.hi = 0.020;
  a.ratio[static_cast<int>(core::ShapeClass::kSheet)] = 30;
  a.ratio[static_cast<int>(core::ShapeClass::kEllipsoid)] = 10;
  a.templates[static_cast<int>(core::ShapeClass::kSheet)] = {rod("sheet_a", 3), rod("sheet_b", 1)};
  a.templates[static_cast<int>(core::ShapeClass::kEllipsoid)] = {rod("ellipsoid_a", 1)};
  MeasuredSieve b;  // 20-30 mm: cones only
  b.label = "20-30 mm", b.lo = 0.020, b.hi = 0.030;
  b.ratio[static_cast<int>(core::ShapeClass::kCone)] = 12;
  b.templates[static_cast<int>(core::ShapeClass::kCone)] = {rod("cone_a", 1)};
  s.measured = {a, b};
  return s;
}

TEST(ParticleFactory, EachSieveClassDrawsItsOwnRatioAndOnlyItsOwnTemplates) {
  const FactorySpec spec = two_sieve_library();
  const ParticleSet ps = make_particles(spec, 21);
  std::map<std::pair<int, std::string>, int> n;  // (sieve class, template) -> particles
  std::array<int, 3> per_class{};
  for (const Particle& p : ps.particles) {
    ++per_class[p.sieve_class];
    ++n[{p.sieve_class, ps.templates[p.tmpl].name}];
    const std::string& name = ps.templates[p.tmpl].name;
    if (p.sieve_class == 1) {  // 10-20 mm
      EXPECT_TRUE(p.shape == core::ShapeClass::kSheet || p.shape == core::ShapeClass::kEllipsoid);
      EXPECT_TRUE(name == "sheet_a" || name == "sheet_b" || name == "ellipsoid_a") << name;
    } else {  // 20-30 mm
      EXPECT_EQ(p.sieve_class, 2);
      EXPECT_EQ(p.shape, core::ShapeClass::kCone);
      EXPECT_EQ(name, "cone_a");
    }
    // Scaled so that the surface's I is the sieve size: L = 13/5 I.
    EXPECT_NEAR(p.length / p.size, 13.0 / 5.0, 1e-12);
  }
  ASSERT_GT(per_class[1], 100);
  ASSERT_GT(per_class[2], 10);
  // Per-cell counts within 3 binomial sigma: sheets 3/4 of 10-20 mm; within the sheets,
  // sheet_a 3/4 by weight.
  auto within = [](int count, int trials, double p) {
    return std::abs(count - trials * p) <= 3 * std::sqrt(trials * p * (1 - p));
  };
  const int sheet_a = n[{1, "sheet_a"}], sheets = sheet_a + n[{1, "sheet_b"}];
  EXPECT_TRUE(within(sheets, per_class[1], 0.75)) << sheets << " of " << per_class[1];
  EXPECT_TRUE(within(sheet_a, sheets, 0.75)) << sheet_a << " of " << sheets;
  const int cones = n[{2, "cone_a"}];
  EXPECT_EQ(cones, per_class[2]);
  // The summary's cells: one per (sieve class, shape) with a ratio, no fallback.
  ASSERT_EQ(ps.cells.size(), 3u);
  for (const CellStats& c : ps.cells) {
    EXPECT_EQ(c.fallback, "") << c.fallback;
    EXPECT_EQ(c.source, "measured");
  }
  EXPECT_NEAR(ps.cells[0].target_ratio + ps.cells[1].target_ratio, 1.0, 1e-12);
}

TEST(ParticleFactory, UnmeasuredCellsFallBackInTheDocumentedOrder) {
  FactorySpec spec = two_sieve_library();
  spec.grading = {0.4, 0.040, {0.010, 0.020, 0.030, 0.040}};  // 30-40 mm was not measured
  spec.shape_ratio = {1, 3, 3, 1, 0};                         // the library's totals
  spec.measured_proportions[static_cast<int>(core::ShapeClass::kPrism)] =
      core::ShapeProportions{1.3, 0.6};
  const ParticleSet ps = make_particles(spec, 5);
  int prisms = 0;
  for (const CellStats& c : ps.cells) {
    if (c.sieve_class != 3) {
      EXPECT_EQ(c.fallback, "");
      continue;
    }
    EXPECT_NE(c.fallback.find("no measured sieve class holds 30-40 mm"), std::string::npos)
        << c.fallback;
    if (c.shape == core::ShapeClass::kCone) {  // 1. the same shape, nearest sieve class
      EXPECT_NE(c.fallback.find("sieve class 20-30 mm"), std::string::npos) << c.fallback;
      EXPECT_EQ(c.templates.at(0).first, "cone_a");
    }
    if (c.shape == core::ShapeClass::kSheet) {
      EXPECT_NE(c.fallback.find("sieve class 10-20 mm"), std::string::npos) << c.fallback;
    }
    if (c.shape == core::ShapeClass::kPrism) {  // 2. never measured: parametric surface
      ++prisms;
      EXPECT_EQ(c.source, "parametric");
      EXPECT_NE(c.fallback.find("measured mean proportions"), std::string::npos) << c.fallback;
    }
  }
  EXPECT_EQ(prisms, 1);
  for (const Particle& p : ps.particles) {
    if (p.shape != core::ShapeClass::kPrism) continue;
    EXPECT_NEAR(p.length / p.size, 1.3, 1e-6);
  }
}

}  // namespace
}  // namespace pipelines

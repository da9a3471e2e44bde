#include "pipelines/compress/particle_factory.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pipelines {
namespace {

FactorySpec small_spec() {
  FactorySpec s;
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

TEST(ParticleFactory, IsReproducibleAndFollowsTheShapeRatioByNumber) {
  FactorySpec spec = small_spec();
  spec.target_mass = 1.0;
  const ParticleSet a = make_particles(spec, 11), b = make_particles(spec, 11);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t k = 0; k < a.particles.size(); ++k)
    EXPECT_EQ(a.particles[k].size, b.particles[k].size);
  const double n = static_cast<double>(a.particles.size());
  const double ratio[5] = {3, 1.2, 2.3, 1.5, 2};
  for (int k = 0; k < kShapeClasses; ++k)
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
    for (std::size_t b = a + 1; b < c.size(); ++b)
      if (body[a] != body[b]) EXPECT_GE(dem::norm(c[a] - c[b]), r[a] + r[b] - 1e-12);
  }
}

}  // namespace
}  // namespace pipelines

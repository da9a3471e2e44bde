#include "pipelines/compress/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "tests/pipelines/compress/synthetic_run.hpp"

namespace pipelines {
namespace {

std::vector<CurvePoint> curve_from(const std::vector<double>& e, const std::vector<double>& s) {
  std::vector<CurvePoint> c(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    c[k].strain = e[k];
    c[k].stress = s[k];
  }
  return c;
}

TEST(Analysis, StrainAtStressInterpolatesTheFirstCrossing) {
  const auto c = curve_from({0, 0.1, 0.2}, {0, 1e6, 3e6});
  EXPECT_NEAR(strain_at_stress(c, 2e6), 0.15, 1e-12);
  EXPECT_TRUE(std::isnan(strain_at_stress(c, 4e6)));
}

TEST(Analysis, StressDropsRunFromAPeakToTheLowestStressBeforeThePeakIsPassed) {
  // Rises to 0.36 MPa, collapses to 0.01 (with the floor), rises to 2 MPa, dips 20 % to 1.6
  // (the floor keeps its stress), then climbs past 2 MPa; the 5 % wobble 0.95 -> 0.9 MPa is
  // not a drop at a 10 % floor.
  auto c = curve_from(
      {0, .01, .02, .03, .04, .05, .06, .07, .08, .09, .10, .11, .12},
      {5e3, 0.2e6, 0.36e6, 0.1e6, 0.01e6, 0.5e6, 0.95e6, 0.9e6, 2e6, 1.7e6, 1.6e6, 1.9e6, 2.5e6});
  for (auto& p : c) p.stress_bottom = 0.25 * p.stress, p.elastic = p.stress * 1e-6;
  c[10].stress_bottom = 0.24 * 2e6;  // the floor keeps its load in the second drop
  c[3].kinetic = 0.02;
  const auto d = find_stress_drops(c, 0.1, 50e3);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].row_peak, 2u);
  EXPECT_EQ(d[0].row_low, 4u);
  EXPECT_DOUBLE_EQ(d[0].stress_peak, 0.36e6);
  EXPECT_DOUBLE_EQ(d[0].stress_low, 0.01e6);
  EXPECT_DOUBLE_EQ(d[0].strain_low, 0.04);
  EXPECT_DOUBLE_EQ(d[0].floor_stress_low, 0.25 * 0.01e6);
  EXPECT_DOUBLE_EQ(d[0].kinetic_max, 0.02);
  EXPECT_EQ(d[1].row_peak, 8u);
  EXPECT_EQ(d[1].row_low, 10u);
  EXPECT_DOUBLE_EQ(d[1].floor_stress_low, 0.24 * 2e6);
  // The first took the floor down with it (97 % for 97 %); in the second the floor fell 4 %
  // for the platen's 20 %.
  EXPECT_EQ(stress_drop_reading(d[0]), "skeleton");
  EXPECT_EQ(stress_drop_reading(d[1]), "platen");
  // At a 4 % floor the wobble at strain 0.06 counts too.
  EXPECT_EQ(find_stress_drops(c, 0.04, 50e3).size(), 3u);
  // A peak below min_stress is no drop; a curve that only rises has none.
  EXPECT_EQ(find_stress_drops(c, 0.1, 0.4e6).size(), 1u);
  EXPECT_TRUE(find_stress_drops(curve_from({0, 0.1}, {1, 2}), 0.1, 0).empty());
  EXPECT_TRUE(find_stress_drops({}, 0.1, 0).empty());
  // A drop still open at the end of the curve counts.
  EXPECT_EQ(find_stress_drops(curve_from({0, 0.1, 0.2}, {1e6, 2e6, 1e6}), 0.1, 0).size(), 1u);
}

TEST(Analysis, PiecewiseFitFindsKnownBreakpoints) {
  // Slopes 0.1, 10, 40, 80, 200 MPa with breaks at strain 0.05, 0.08, 0.12, 0.16.
  std::vector<double> x, y;
  double s = 0;
  const double br[] = {0.05, 0.08, 0.12, 0.16}, slope[] = {0.1e6, 10e6, 40e6, 80e6, 200e6};
  for (int k = 0; k <= 400; ++k) {
    const double e = k * 0.0005;
    x.push_back(e);
    int seg = 0;
    while (seg < 4 && e > br[seg] + 1e-12) ++seg;
    if (k > 0) s += slope[seg] * 0.0005;
    y.push_back(s);
  }
  const std::vector<std::size_t> b = piecewise_breakpoints(x, y, 4);
  ASSERT_EQ(b.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(x[b[k]], br[k], 0.0031) << k;
}

TEST(Analysis, ModuliOverIntervalsAndExperimentError) {
  // Linear at 50 MPa: every interval modulus is 50 MPa.
  std::vector<double> e, s;
  for (int k = 0; k <= 100; ++k) {
    e.push_back(k * 0.001);
    s.push_back(k * 0.001 * 50e6);
  }
  const auto c = curve_from(e, s);
  const MacroAnalysis m = analyse_macro(c, {1e6, 4e6}, 4);
  ASSERT_EQ(m.moduli.size(), 3u);
  for (const ModulusInterval& iv : m.moduli) EXPECT_NEAR(iv.modulus, 50e6, 1e3);
  EXPECT_NEAR(m.moduli[2].stress_hi, 5e6, 1);
  // A measured curve 10 % stiffer in strain terms: E_R = |e_p - e_n| / e_p.
  const ExperimentComparison x = compare_with_experiment(c, {{1e6, 0.025}, {2e6, 0.05}});
  EXPECT_NEAR(x.relative_error[0], 0.2, 1e-9);
  EXPECT_NEAR(x.relative_error[1], 0.2, 1e-9);
  EXPECT_NEAR(x.mean_error, 0.2, 1e-9);
}

TEST(Analysis, ReadsExperimentalCsvAndNamesBadLines) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "pipes_exp_test.csv";
  {
    std::ofstream o(f);
    o << "stress_MPa,strain\n0.1,0.046\n1.1,0.078\n";
  }
  const auto v = read_experimental_csv(f);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[1].first, 1.1e6, 1e-6);
  {
    std::ofstream o(f);
    o << "stress_MPa,strain\n0.1,abc\n";
  }
  try {
    read_experimental_csv(f);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

TEST(Analysis, RotationAngleOfAQuarterTurn) {
  const dem::Quat a{}, b = dem::quat_from_rotation_vector({0, 0, M_PI / 2});
  EXPECT_NEAR(rotation_angle(a, b), M_PI / 2, 1e-12);
}

// Four sphere-sphere contacts of 2, 3, 4 and 11 N between the same two particles: four
// contacts (EDEM counts sphere pairs) but one particle pair; the study's rule (> 11/3 N) makes
// 4 and 11 N strong, Radjai's mean split (> 5 N) only 11 N.
TEST(Analysis, StrongAndWeakByTheStudysRuleAndByTheMeanForce) {
  const CompressionRun run = testing::synthetic_run();
  StateSnapshot s = run.snapshots[1];
  const dem::ContactRecord proto = s.contacts[0];
  s.contacts.clear();
  for (double f : {2.0, 3.0, 4.0, 11.0}) {
    dem::ContactRecord c = proto;
    c.force = {0, 0, f};
    c.normal_force = f;
    s.contacts.push_back(c);
  }
  const MicroState m = analyse_state(s, run, 1.0 / 3.0, 4);
  EXPECT_EQ(m.chains, 4);
  EXPECT_EQ(m.pairs, 1);
  EXPECT_DOUBLE_EQ(m.max_force, 11.0);
  EXPECT_DOUBLE_EQ(m.mean_force, 5.0);
  EXPECT_EQ(m.strong, 2);
  EXPECT_EQ(m.weak, 2);
  EXPECT_EQ(m.strong_mean, 1);
  EXPECT_EQ(m.weak_mean, 3);
}

// A particle squeezed between two equal and opposite forces carries 2F with a zero vector sum;
// a particle on the floor with one contact has Σ|F| = |Σ F| exactly; the reaction of a pair
// contact acts on j.
TEST(Analysis, ParticleForcesVectorSumAndSumOfMagnitudes) {
  dem::ContactRecord top, bottom, wall;
  top.body_i = 0, top.body_j = 1, top.force = {0, 0, -30};  // body 1 pushes body 0 down
  bottom.body_i = 0, bottom.wall = 0, bottom.force = {0, 0, 30};
  wall.body_i = 2, wall.wall = 0, wall.force = {3, 0, 4};
  const ParticleForces p = particle_forces({top, bottom, wall}, 3);
  EXPECT_DOUBLE_EQ(dem::norm(p.resultant[0]), 0.0);
  EXPECT_DOUBLE_EQ(p.magnitude_sum[0], 60.0);
  EXPECT_EQ(p.contacts[0], 2);
  EXPECT_DOUBLE_EQ(p.resultant[1].z, 30.0);  // the reaction on j
  EXPECT_DOUBLE_EQ(p.magnitude_sum[1], 30.0);
  EXPECT_EQ(p.contacts[2], 1);
  EXPECT_DOUBLE_EQ(p.magnitude_sum[2], 5.0);
  EXPECT_DOUBLE_EQ(dem::norm(p.resultant[2]), 5.0);
  // analyse_state reports the largest and the mean over the particles in contact.
  const CompressionRun run = testing::synthetic_run();
  StateSnapshot s = run.snapshots[1];
  s.contacts = {top, bottom};
  const MicroState m = analyse_state(s, run, 1.0 / 3.0, 4);
  EXPECT_EQ(m.particles_in_contact, 2);
  EXPECT_DOUBLE_EQ(m.particle_magnitude_sum_max, 60.0);
  EXPECT_DOUBLE_EQ(m.particle_magnitude_sum_mean, 45.0);
  EXPECT_DOUBLE_EQ(m.particle_resultant_max, 30.0);
  EXPECT_DOUBLE_EQ(m.particle_resultant_mean, 15.0);
}

// Tracked particles come from the section |y| <= slab/2 only, spread over the height ranks.
TEST(Analysis, TrackedParticlesAreTheSectionsSpreadOverTheHeight) {
  std::vector<dem::Vec3> pos;
  for (int k = 0; k < 100; ++k) pos.push_back({0, k % 2 ? 0.05 : 0.0, 0.001 * k});  // odd: out
  const std::vector<std::int32_t> t = choose_tracked(pos, 5, 0.02);
  ASSERT_EQ(t.size(), 5u);
  for (std::int32_t b : t) EXPECT_EQ(b % 2, 0) << b;
  // 50 candidates at z = 0, 2, ..., 98 mm: the middles of five runs of ten ranks.
  EXPECT_EQ(t, (std::vector<std::int32_t>{10, 30, 50, 70, 90}));
  EXPECT_EQ(choose_tracked(pos, 80, 0.02).size(), 50u);  // all of the section
  EXPECT_TRUE(choose_tracked(pos, 0, 0.02).empty());
  EXPECT_EQ(choose_tracked(pos, 5, 0.02), t);  // deterministic
}

// Motion per third of H0 by the first sample's height, from the first to the last sample.
TEST(Analysis, TrackedMotionByThirdOfTheBedHeight) {
  std::vector<TrajectorySample> s;
  // Body 4 low (z 10 mm) moves 1 mm down, body 7 high (z 80 mm) 3 then 4 mm (3-4-5 triangle).
  s.push_back({0, 0, 0, 4, {0, 0, 0.010}, {}, 0});
  s.push_back({0, 0, 0, 7, {0, 0, 0.080}, {}, 0});
  s.push_back({10, 1, 0.01, 4, {0, 0, 0.0095}, {}, 0});
  s.push_back({10, 1, 0.01, 7, {0.001, 0, 0.078}, {}, 0});
  s.push_back({20, 2, 0.02, 4, {0, 0, 0.009}, {}, 0});
  s.push_back({20, 2, 0.02, 7, {0.003, 0, 0.076}, {}, 0});
  const TrackedMotion m = tracked_motion(s, 0.09);
  EXPECT_EQ(m.count[0], 1);
  EXPECT_EQ(m.count[1], 0);
  EXPECT_EQ(m.count[2], 1);
  EXPECT_NEAR(m.max_displacement[0], 0.001, 1e-15);
  EXPECT_NEAR(m.max_displacement[2], 0.005, 1e-15);
  EXPECT_NEAR(m.mean_vertical_displacement[2], -0.004, 1e-15);
  EXPECT_EQ(m.max_displacement[1], 0.0);
}

}  // namespace
}  // namespace pipelines

// Load-aware time step: the stiffest contact of a resting sphere has the Hertz stiffness
// k_n = 2 E* sqrt(R* delta) at the static overlap, and the run warns once, with the numbers,
// exactly when dt passes the stated fraction of 2 sqrt(m*/k_n).
#include "dem/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/contact_hertz_mindlin.hpp"
#include "dem/system.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

constexpr double kR = 2e-3;

System resting_sphere(double contact_dt_fraction, double g = 9.81) {
  Settings s;
  s.gravity = {0, 0, -g};
  s.contact_dt_fraction = contact_dt_fraction;
  System sys(s, testing::study_materials(0.16, 0.44, 0.0, 0.2, 0.27, 0.0));
  sys.add_wall(testing::floor_plane());
  sys.add_sphere(kR, 0, {{0, 0, kR}, {}, {}, {}});
  sys.initialize();
  return sys;
}

TEST(TimeStep, StiffestContactOfARestingSphereIsTheHertzStiffnessAtTheStaticOverlap) {
  System sys = resting_sphere(0.0, 100.0);
  sys.step(40000);
  const StiffestContact c = sys.stiffest_contact();
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.wall, 0);
  const double m = sys.body_mass()[0], e_star = sys.materials().pair(0, 1).e_star;
  const double delta = hertz_static_overlap(m * 100.0, kR, e_star);
  EXPECT_NEAR(c.overlap, delta, 1e-3 * delta);
  const double k = 2 * e_star * std::sqrt(kR * delta);
  EXPECT_NEAR(c.normal_stiffness, k, 2e-3 * k);
  EXPECT_EQ(c.effective_mass, m);
  EXPECT_NEAR(c.critical_dt(), 2 * std::sqrt(m / k), 1e-3 * 2 * std::sqrt(m / k));
  EXPECT_TRUE(sys.warnings().empty());  // check disabled
}

TEST(TimeStep, WarnsOnceWithTheNumbersWhenDtPassesTheFraction) {
  // At 1 g the resting contact's dt / (2 sqrt(m*/k_n)) is about 0.017 for dt = 0.2 T_R.
  System probe = resting_sphere(0.0);
  probe.step(20000);
  const double ratio = probe.dt() / probe.stiffest_contact().critical_dt();
  ASSERT_GT(ratio, 0.01);
  ASSERT_LT(ratio, 0.03);

  System strict = resting_sphere(0.9 * ratio);
  strict.step(20000);
  ASSERT_EQ(strict.warnings().size(), 1u);
  const std::string& w = strict.warnings()[0];
  EXPECT_NE(w.find("critical step"), std::string::npos) << w;
  EXPECT_NE(w.find("wall 'floor'"), std::string::npos) << w;
  EXPECT_NE(w.find("k_n = "), std::string::npos) << w;
  strict.step(20000);
  EXPECT_EQ(strict.warnings().size(), 1u);  // once

  System loose = resting_sphere(1.1 * ratio);
  loose.step(20000);
  EXPECT_TRUE(loose.warnings().empty());
}

TEST(TimeStep, DefaultFractionHoldsAtTheStudyStressOfFourPointFiveMegapascals) {
  // A simple cubic stack carries F = 4 sigma r^2 per contact; at 4.5 MPa, dt = 0.2 T_R is
  // 0.116 of 2 sqrt(m*/k_n) for a gangue pair (docs/physics.md): below the default 0.2.
  MaterialTable m = testing::study_materials();
  m.mix();
  const Material g = resolved(m.material(0));
  const double r = 1e-3, sigma = 4.5e6;
  const double mass = g.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double e_star = m.pair(0, 0).e_star, r_star = r / 2, m_star = mass / 2;
  const double delta = hertz_static_overlap(4 * sigma * r * r, r_star, e_star);
  const double k = 2 * e_star * std::sqrt(r_star * delta);
  const double dt = 0.2 * rayleigh_time(r, g.density, g.shear_modulus, g.poisson_ratio);
  const double ratio = dt / (2 * std::sqrt(m_star / k));
  EXPECT_NEAR(ratio, 0.116, 0.001);
  EXPECT_LT(ratio, Settings{}.contact_dt_fraction);
}

}  // namespace
}  // namespace dem

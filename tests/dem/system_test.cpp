// Validation of the sphere DEM core against closed-form Hertz results (Johnson 1985) and the
// benchmark tests of Chung & Ooi (2011, Granular Matter 13:643).
#include "dem/system.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "dem/contact_hertz_mindlin.hpp"
#include "test_util.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dem {
namespace {

using testing::floor_plane;
using testing::study_materials;

constexpr double kRadius = 2e-3;  // [m]

double sphere_mass(double r, double rho = 2700.0) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

Settings no_gravity(double dt) {
  Settings s;
  s.gravity = {0, 0, 0};
  s.dt = dt;
  return s;
}

struct ImpactResult {
  double contact_time = 0, max_overlap = 0;
  double rebound_speed = 0;
};

// Two identical spheres approaching head-on along x with relative speed v0.
ImpactResult head_on(double e, double v0, double dt) {
  System sys(no_gravity(dt), study_materials(e, 0.0, 0.0));
  const double gap = 1e-7;
  sys.add_sphere(kRadius, 0, {{-kRadius - gap, 0, 0}, {}, {0.5 * v0, 0, 0}, {}});
  sys.add_sphere(kRadius, 0, {{kRadius + gap, 0, 0}, {}, {-0.5 * v0, 0, 0}, {}});
  sys.initialize();
  ImpactResult r;
  long in_contact = 0;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    sys.step();
    const double d = 2 * kRadius - norm(sys.body_position()[1] - sys.body_position()[0]);
    if (d > 0) {
      touched = true;
      ++in_contact;
      r.max_overlap = std::max(r.max_overlap, d);
    } else if (touched) {
      break;
    }
  }
  r.contact_time = in_contact * dt;
  r.rebound_speed = sys.body_velocity()[1].x - sys.body_velocity()[0].x;
  return r;
}

TEST(Validation, ElasticHeadOnImpactMatchesHertzDurationAndOverlap) {
  const MaterialTable m = [] {
    MaterialTable t = study_materials();
    t.mix();
    return t;
  }();
  const double e_star = m.pair(0, 0).e_star;
  const double m_star = 0.5 * sphere_mass(kRadius), r_star = 0.5 * kRadius, v0 = 1.0;
  const double tc = hertz_contact_time(m_star, r_star, e_star, v0);
  const ImpactResult r = head_on(1.0, v0, tc / 1000);
  EXPECT_NEAR(r.contact_time / tc, 1.0, 0.01);
  EXPECT_NEAR(r.max_overlap / hertz_max_overlap(m_star, r_star, e_star, v0), 1.0, 0.01);
  EXPECT_NEAR(r.rebound_speed / v0, 1.0, 1e-3);
}

TEST(Validation, ElasticSphereOnWallMatchesHertzDurationAndOverlap) {
  MaterialTable m = study_materials(0.16, 0.0, 0.0, 1.0, 0.0, 0.0);
  m.mix();
  const double e_star = m.pair(0, 1).e_star;
  const double mass = sphere_mass(kRadius), v0 = 1.0;
  const double tc = hertz_contact_time(mass, kRadius, e_star, v0);
  const double dt = tc / 1000;
  System sys(no_gravity(dt), m);
  sys.add_wall(floor_plane());
  sys.add_sphere(kRadius, 0, {{0, 0, kRadius + 1e-7}, {}, {0, 0, -v0}, {}});
  sys.initialize();
  long in_contact = 0;
  double max_overlap = 0;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    sys.step();
    const double d = kRadius - sys.body_position()[0].z;
    if (d > 0) {
      touched = true;
      ++in_contact;
      max_overlap = std::max(max_overlap, d);
    } else if (touched) {
      break;
    }
  }
  EXPECT_NEAR(in_contact * dt / tc, 1.0, 0.01);
  EXPECT_NEAR(max_overlap / hertz_max_overlap(mass, kRadius, e_star, v0), 1.0, 0.01);
  EXPECT_NEAR(sys.body_velocity()[0].z / v0, 1.0, 1e-3);
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, DampedHeadOnImpactReturnsTheInputRestitution) {
  const double e = GetParam();
  const MaterialTable m = [] {
    MaterialTable t = study_materials();
    t.mix();
    return t;
  }();
  const double tc =
      hertz_contact_time(0.5 * sphere_mass(kRadius), 0.5 * kRadius, m.pair(0, 0).e_star, 1.0);
  const ImpactResult r = head_on(e, 1.0, tc / 1000);
  EXPECT_NEAR(r.rebound_speed / e, 1.0, 0.02) << "measured e = " << r.rebound_speed;
}

INSTANTIATE_TEST_SUITE_P(StudyRange, Restitution, ::testing::Values(0.16, 0.3, 0.5, 0.7, 0.9));

// Chung & Ooi (2011) test 6: oblique impact of a sphere on a flat wall. A rigid-body
// impulse analysis gives the gross-sliding regime: v_t' = v_t - mu J_n / m,
// w' R = 5/2 mu J_n / m with J_n = m (1 + e) v_n, valid while v_t / v_n > 7/2 mu (1 + e). In
// every regime the angular momentum about the contact point is conserved:
// v_t' + 2/5 R w' = v_t. Our Coulomb cap is mu * max(F_n, 0) (docs/physics.md): during the
// brief attractive tail of a damped contact the cap is zero, so the tangential impulse is mu
// times the *repulsive* normal impulse J_n+, a few per cent above mu J_n at e = 0.5.
struct Oblique {
  double vt_out, w_out, vn_out;
  double impulse_ratio;         ///< tangential impulse / repulsive normal impulse
  double repulsive_over_total;  ///< J_n+ / J_n
};

Oblique oblique_impact(double angle_deg, double e, double mu) {
  MaterialTable m = study_materials(0.16, 0.44, 0.0, e, mu, 0.0);
  m.mix();
  const double mass = sphere_mass(kRadius), v = 1.0;
  const double tc = hertz_contact_time(mass, kRadius, m.pair(0, 1).e_star, v);
  const double a = angle_deg * std::numbers::pi / 180;
  const double dt = tc / 1000;
  System sys(no_gravity(dt), m);
  sys.add_wall(floor_plane());
  const double vn = v * std::cos(a), vt = v * std::sin(a);
  sys.add_sphere(kRadius, 0, {{0, 0, kRadius + 1e-7}, {}, {vt, 0, -vn}, {}});
  sys.initialize();
  bool touched = false;
  double j_pos = 0;
  for (int s = 0; s < 200000; ++s) {
    sys.step();
    const double fn = -sys.wall_force(0).z;  // force of the wall on the sphere
    j_pos += std::max(fn, 0.0) * dt;
    const bool in = kRadius - sys.body_position()[0].z > 0;
    if (in) touched = true;
    if (touched && !in) break;
  }
  const Vec3 vel = sys.body_velocity()[0], w = sys.body_angular_velocity()[0];
  const double j_n = mass * (vel.z + vn);
  // Rolling in +x on the floor is w_y > 0.
  return {vel.x, w.y, vel.z, mass * (vt - vel.x) / j_pos, j_pos / j_n};
}

TEST(Validation, ObliqueImpactFollowsSlidingAndStickingRegimes) {
  const double e = 0.5, mu = 0.3, v = 1.0;
  const double critical_deg = std::atan(3.5 * mu * (1 + e)) * 180 / std::numbers::pi;  // ~57.7
  for (double deg : {5.0, 15.0, 30.0, 45.0, 65.0, 75.0, 85.0}) {
    const Oblique o = oblique_impact(deg, e, mu);
    const double a = deg * std::numbers::pi / 180;
    const double vn = v * std::cos(a), vt = v * std::sin(a);
    EXPECT_NEAR(o.vn_out / vn, e, 0.02 * e) << deg;
    // Torque arm and impulse consistency, both regimes.
    EXPECT_NEAR(o.vt_out + 0.4 * kRadius * o.w_out, vt, 2e-3 * v) << deg;
    if (deg > critical_deg + 5) {
      EXPECT_NEAR(o.impulse_ratio, mu, 0.005 * mu) << deg;
      const double jt = mu * (1 + e) * vn * o.repulsive_over_total;  // per unit mass
      EXPECT_NEAR(o.vt_out, vt - jt, 0.005 * vt) << deg;
      EXPECT_NEAR(o.w_out * kRadius, 2.5 * jt, 0.005 * vt) << deg;
      // And the rigid-body formula with J_n itself, to the size of the attractive tail.
      EXPECT_NEAR(o.vt_out, vt - mu * (1 + e) * vn, 0.05 * mu * (1 + e) * vn) << deg;
    } else if (deg < critical_deg - 20) {
      // Sticking: the tangential impulse stays below the Coulomb bound, and the sphere
      // leaves close to rolling (rigid limit v_t' = 5/7 v_t; tangential compliance moves
      // it by a few tenths at most, Maw, Barber & Fawcett 1976).
      EXPECT_LT(o.impulse_ratio, mu) << deg;
      EXPECT_NEAR(o.vt_out / vt, 5.0 / 7.0, 0.25) << deg;
    }
  }
}

TEST(Validation, SphereRestingOnAPlaneSettlesToTheStaticHertzOverlap) {
  MaterialTable m = study_materials();
  m.mix();
  const double r = 5e-3, mass = sphere_mass(r);
  const double e_star = m.pair(0, 1).e_star;
  Settings s;
  s.dt_fraction = 0.1;
  System sys(s, m);
  sys.add_wall(floor_plane());
  sys.add_sphere(r, 0, {{0, 0, r}, {}, {}, {}});
  sys.initialize();
  sys.step(static_cast<int>(0.05 / sys.dt()));
  const double overlap = r - sys.body_position()[0].z;
  EXPECT_NEAR(overlap / hertz_static_overlap(mass * 9.81, r, e_star), 1.0, 0.01);
  EXPECT_NEAR(sys.wall_force(0).z / (-mass * 9.81), 1.0, 1e-3);
}

TEST(Validation, RollingFrictionDeceleratesARollingSphereAtFiveSeventhsMuRG) {
  const double mu_r = 0.05, r = 5e-3, v0 = 0.5;
  MaterialTable m = study_materials(0.16, 0.44, 0.05, 0.23, 0.9, mu_r);
  m.mix();
  Settings s;
  s.dt_fraction = 0.2;
  System sys(s, m);
  sys.add_wall(floor_plane());
  const double z0 = r - hertz_static_overlap(sphere_mass(r) * 9.81, r, m.pair(0, 1).e_star);
  sys.add_sphere(r, 0, {{0, 0, z0}, {}, {v0, 0, 0}, {0, v0 / r, 0}});
  sys.initialize();
  sys.step(static_cast<int>(0.005 / sys.dt()));  // let the start transient pass
  const double t1 = sys.time(), v1 = sys.body_velocity()[0].x;
  sys.step(static_cast<int>(0.05 / sys.dt()));
  const double decel = (v1 - sys.body_velocity()[0].x) / (sys.time() - t1);
  EXPECT_NEAR(decel / (5.0 / 7.0 * mu_r * 9.81), 1.0, 0.03) << decel;
  // Still rolling: the contact point is at rest.
  EXPECT_NEAR(sys.body_velocity()[0].x - r * sys.body_angular_velocity()[0].y, 0.0, 1e-3);
}

std::vector<Wall> box_walls(double side) {
  std::vector<Wall> w;
  const Vec3 normals[6] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  const Vec3 points[6] = {{0, 0, 0},        {0, 0, side},      {-side / 2, 0, 0},
                          {side / 2, 0, 0}, {0, -side / 2, 0}, {0, side / 2, 0}};
  for (int k = 0; k < 6; ++k) {
    Wall x;
    x.name = "box" + std::to_string(k);
    x.material = 1;
    x.point = points[k];
    x.normal = normals[k];
    w.push_back(x);
  }
  return w;
}

/// Drops n bodies at random, non-overlapping, into the box: spheres of radius 2-3 mm, or,
/// with `clump` >= 0, every second body a clump of that template (bounding radius <= 3 mm).
void fill_box(System& sys, int n, double side, unsigned seed, int clump = -1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> placed;
  std::vector<double> radii;
  while (static_cast<int>(placed.size()) < n) {
    const bool as_clump = clump >= 0 && placed.size() % 2 == 1;
    const double r = as_clump ? 3e-3 : 2e-3 + 1e-3 * (u(rng) + 1) / 2;
    const Vec3 p{u(rng) * (side / 2 - r), u(rng) * (side / 2 - r),
                 side / 2 + u(rng) * (side / 2 - r)};
    bool ok = true;
    for (std::size_t k = 0; k < placed.size(); ++k)
      if (norm(placed[k] - p) < r + radii[k]) ok = false;
    if (!ok) continue;
    placed.push_back(p);
    radii.push_back(r);
    const Vec3 v{u(rng) * 0.5, u(rng) * 0.5, u(rng) * 0.5};
    if (as_clump)
      sys.add_clump(clump, 0,
                    {p,
                     normalized(Quat{u(rng), u(rng), u(rng), u(rng)}),
                     v,
                     {20 * u(rng), 20 * u(rng), 20 * u(rng)}});
    else
      sys.add_sphere(r, 0, {p, {}, v, {}});
  }
}

TEST(Validation, ElasticFrictionlessBoxConservesTotalEnergy) {
  MaterialTable m = study_materials(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
  Settings s;
  s.dt_fraction = 0.1;
  System sys(s, m);
  const double side = 0.04;
  for (const Wall& w : box_walls(side)) sys.add_wall(w);
  fill_box(sys, 60, side, 7);
  sys.initialize();
  const double e0 = sys.energy().total();
  double worst = 0;
  const int steps = static_cast<int>(0.05 / sys.dt());
  for (int k = 0; k < 20; ++k) {
    sys.step(steps / 20);
    worst = std::max(worst, std::abs(sys.energy().total() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(sys.n_rebuilds(), 1);  // the neighbour list was rebuilt along the way
}

TEST(Determinism, ResultsDoNotDependOnTheThreadCount) {
#ifdef _OPENMP
  // 700 bodies, half of them spinning three-sphere clumps: above the serial threshold
  // (kParallelMin = 512), so every loop of the step really runs on the threads.
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Settings s;
    System sys(s, study_materials());
    for (const Wall& w : box_walls(0.06)) sys.add_wall(w);
    BodyTemplate t;
    t.centers = {{-1.4e-3, 0, 0}, {0.6e-3, 0.8e-3, 0}, {0.6e-3, -0.5e-3, 0.9e-3}};
    t.radii = {1.6e-3, 1.4e-3, 1.2e-3};
    fill_box(sys, 700, 0.06, 11, sys.add_template(t));
    sys.initialize();
    sys.step(2000);
    return std::make_pair(std::vector<Vec3>(sys.body_position()),
                          std::vector<Quat>(sys.body_orientation()));
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(a.first.size(), 700u);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t k = 0; k < a.first.size(); ++k) {
    EXPECT_EQ(a.first[k].x, b.first[k].x);
    EXPECT_EQ(a.first[k].y, b.first[k].y);
    EXPECT_EQ(a.first[k].z, b.first[k].z);
    EXPECT_EQ(a.second[k].w, b.second[k].w);
    EXPECT_EQ(a.second[k].x, b.second[k].x);
  }
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(Profiling, PhaseTimesAddUpToTheSteppingTime) {
  Settings s;
  System sys(s, study_materials());
  for (const Wall& w : box_walls(0.04)) sys.add_wall(w);
  fill_box(sys, 100, 0.04, 5);
  sys.initialize();
  EXPECT_EQ(sys.phase_times().total(), 0.0);  // initialize() is not a step
  const auto t0 = std::chrono::steady_clock::now();
  sys.step(500);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const PhaseTimes& p = sys.phase_times();
  EXPECT_GT(p.pairs, 0.0);
  EXPECT_GT(p.gather, 0.0);
  EXPECT_GT(p.integrate, 0.0);
  EXPECT_GE(p.rebuild, 0.0);
  EXPECT_GE(p.other, 0.0);
  EXPECT_LE(p.total(), wall);
  EXPECT_GT(p.total(), 0.9 * wall);  // nothing of the step is left out
}

TEST(SystemErrors, TooLargeTimeStepIsRefusedNamingTheRayleighTime) {
  Settings s;
  s.dt = 1e-3;
  System sys(s, study_materials());
  sys.add_sphere(kRadius, 0, {{0, 0, 0.01}, {}, {}, {}});
  try {
    sys.initialize();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Rayleigh"), std::string::npos);
  }
}

// A body that moves more than half the smallest sphere radius in one step cannot be resolved
// by the contact detection: the run is unstable even while every number is finite (a 2 kg
// compression at a soft modulus once ended with the bed at 38 km/s and a "stress" of 577 MPa).
// The check runs with the non-finite one, every finite_check_interval steps.
TEST(SystemErrors, ABodyMovingHalfTheSmallestRadiusInOneStepStopsTheRun) {
  Settings s;
  s.gravity = {0, 0, 0};
  System sys(s, study_materials());
  sys.add_sphere(kRadius, 0, {{0, 0, 0}, {}, {}, {}});
  // dt * v just below the limit: runs.
  sys.add_sphere(0.5 * kRadius, 0, {{1, 0, 0}, {}, {}, {}});
  sys.initialize();
  const double limit_speed = 0.5 * (0.5 * kRadius) / sys.dt();
  System ok(s, study_materials());
  ok.add_sphere(kRadius, 0, {{0, 0, 0}, {}, {0.99 * limit_speed, 0, 0}, {}});
  ok.add_sphere(0.5 * kRadius, 0, {{1, 0, 0}, {}, {}, {}});
  ok.initialize();
  EXPECT_NO_THROW(ok.step(s.finite_check_interval));
  System fast(s, study_materials());
  fast.add_sphere(kRadius, 0, {{0, 0, 0}, {}, {1.01 * limit_speed, 0, 0}, {}});
  fast.add_sphere(0.5 * kRadius, 0, {{1, 0, 0}, {}, {}, {}});
  fast.initialize();
  try {
    fast.step(s.finite_check_interval);
    FAIL() << "a body moving " << 1.01 * limit_speed << " m/s was not stopped";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unstable"), std::string::npos) << m;
    EXPECT_NE(m.find("body 0"), std::string::npos) << m;
    EXPECT_NE(m.find("dt_fraction"), std::string::npos) << m;
  }
}

TEST(SystemErrors, NegativeRadiusIsRefused) {
  System sys(Settings{}, study_materials());
  EXPECT_THROW(sys.add_sphere(-1e-3, 0, {{0, 0, 0}, {}, {}, {}}), std::invalid_argument);
}

TEST(SystemErrors, MissingInteractionIsRefusedNamingBothMaterials) {
  MaterialTable m;
  m.add({"a", 2700, 15e9, 0, 0.2});
  m.add({"b", 7850, 193e9, 0, 0.28});
  m.set_interaction(0, 0, {0.5, 0.5, 0.0});
  System sys(Settings{}, m);
  sys.add_wall(floor_plane(1));
  sys.add_sphere(kRadius, 0, {{0, 0, 0.01}, {}, {}, {}});
  try {
    sys.initialize();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'a' and 'b'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dem

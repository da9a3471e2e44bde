// The SIMD batch kernel against the scalar reference law, contact by contact: random pairs
// of spheres and of clump members (levers off the centre of mass), sticking and sliding,
// loaded and unloaded springs, rolling friction in both forms, overlaps from 1e-12 of the
// radius up; and the whole step with the batch kernel, against the scalar kernel and across
// thread counts.
#include "dem/contact_batch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dem/contact_hertz_mindlin.hpp"
#include "dem/material.hpp"
#include "dem/rolling_friction.hpp"
#include "dem/system.hpp"
#include "test_util.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dem {
namespace {

struct Reference {
  Vec3 force, ti, tj, spring;
};

/// One contact as the scalar pair kernel evaluates a clump pair (the general levers).
Reference scalar_contact(const Vec3& xi, const Vec3& xj, double ri, double rj, const Vec3& ci,
                         const Vec3& cj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
                         const Vec3& wj, double m_star, const PairParams& p, double dt, Vec3 spring,
                         BatchRolling rolling) {
  const Vec3 dij = xi - xj;
  const double dist = norm(dij), sum = ri + rj;
  const Vec3 n = (1.0 / dist) * dij;
  const double overlap = sum - dist;
  const double arm_j = rj - 0.5 * overlap;
  const Vec3 c = xj + arm_j * n;
  const Vec3 li = c - ci, lj = c - cj;
  const Vec3 v_rel = (vi + cross(wi, li)) - (vj + cross(wj, lj));
  const ContactKinematics kin{n, overlap, v_rel, ri * rj / sum, m_star};
  const ContactForce f = hertz_mindlin(kin, p, dt, spring);
  Vec3 ti = cross(li, f.force), tj = cross(lj, -f.force);
  if (rolling == BatchRolling::kLiggghts) {
    const Vec3 roll = rolling_torque_cdt(p.mu_r, f.normal_force, kin.r_star, wi - wj);
    ti += roll;
    tj -= roll;
  } else if (rolling == BatchRolling::kEdem) {
    ti += rolling_torque_cdt(p.mu_r, f.normal_force, norm(li), wi);
    tj += rolling_torque_cdt(p.mu_r, f.normal_force, norm(lj), wj);
  }
  return {f.force, ti, tj, spring};
}

double rel(const Vec3& a, const Vec3& b, double scale) { return norm(a - b) / scale; }

/// Lane c's pair parameters and tangential spring, as the kernels' fillers write them.
void put_params_and_spring(ContactBatch& b, int c, const PairParams& p, const Vec3& spring) {
  b.e_star[c] = p.e_star, b.g_star[c] = p.g_star, b.beta[c] = p.beta;
  b.mu_s[c] = p.mu_s, b.mu_r[c] = p.mu_r, b.ratio[c] = p.stiffness_ratio_sqrt;
  b.sx[c] = spring.x, b.sy[c] = spring.y, b.sz[c] = spring.z;
}

TEST(ContactBatch, AgreesWithTheScalarLawOnRandomContacts) {
  std::mt19937 rng(20261219);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const double dt = 1e-6;
  std::printf("batch kernel target: %s\n", batch_kernel_target());
  for (BatchRolling rolling : {BatchRolling::kNone, BatchRolling::kLiggghts, BatchRolling::kEdem}) {
    ContactBatch b;
    std::vector<Reference> ref;
    std::vector<double> force_scale, torque_scale;
    int sliding = 0, sticking = 0;
    for (int c = 0; c < kBatchCapacity; ++c) {
      const double ri = 2e-3 + 2e-3 * pos(rng), rj = 2e-3 + 2e-3 * pos(rng);
      // Overlaps from 1e-12 of the smaller radius (a contact that just began) to 2 %: drawn
      // until the positions, as rounded, really overlap (dist^2 < (ri + rj)^2, the kernel's
      // test), as every contact given to the batch does.
      Vec3 n, xi, xj;
      double overlap = 0;
      do {
        overlap = std::min(ri, rj) * std::pow(10.0, -12 + 10.3 * pos(rng));
        const Vec3 dir{u(rng), u(rng), u(rng) + 1e-3};
        n = (1.0 / norm(dir)) * dir;
        xj = {u(rng) * 0.05, u(rng) * 0.05, u(rng) * 0.05};
        xi = xj + (ri + rj - overlap) * n;
      } while (!(norm2(xi - xj) < (ri + rj) * (ri + rj)));
      // Half the contacts between plain spheres (centre = centre of mass), half between clump
      // members whose body centre lies a few mm away.
      const bool clumps = c % 2 == 1;
      const Vec3 ci = clumps ? xi + 3e-3 * Vec3{u(rng), u(rng), u(rng)} : xi;
      const Vec3 cj = clumps ? xj + 3e-3 * Vec3{u(rng), u(rng), u(rng)} : xj;
      const Vec3 vi{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)}, vj{0.1 * u(rng), 0.1 * u(rng), 0};
      // A quarter of the bodies do not spin (rolling friction's zero-omega edge).
      const Vec3 wi = c % 4 == 0 ? Vec3{} : Vec3{20 * u(rng), 20 * u(rng), 20 * u(rng)};
      const Vec3 wj{20 * u(rng), 20 * u(rng), 20 * u(rng)};
      const double m_star = 1e-4 * (0.2 + pos(rng));
      const PairParams p =
          make_pair_params(7.78e9 * (0.5 + pos(rng)), 1.74e9, 0.16 + 0.5 * pos(rng),
                           0.1 + 0.5 * pos(rng), rolling == BatchRolling::kNone ? 0.0 : 0.05);
      // Springs: none, small (sticking), large (sliding), and off the tangent plane.
      const int kind = c % 3;
      Vec3 spring = kind == 0   ? Vec3{}
                    : kind == 1 ? 1e-9 * Vec3{u(rng), u(rng), u(rng)}
                                : overlap * Vec3{u(rng), u(rng), u(rng)};
      const Reference r =
          scalar_contact(xi, xj, ri, rj, ci, cj, vi, vj, wi, wj, m_star, p, dt, spring, rolling);
      ref.push_back(r);
      const double fs = std::max(norm(r.force), 1e-30);
      force_scale.push_back(fs);
      torque_scale.push_back(fs * (ri + rj + 6e-3));
      const Vec3 dij = xi - xj;
      b.dx[c] = dij.x, b.dy[c] = dij.y, b.dz[c] = dij.z, b.dist2[c] = norm2(dij);
      b.ri[c] = ri, b.rj[c] = rj, b.m_star[c] = m_star;
      const Vec3 oi = xi - ci, oj = xj - cj, dv = vi - vj;
      b.oix[c] = oi.x, b.oiy[c] = oi.y, b.oiz[c] = oi.z;
      b.ojx[c] = oj.x, b.ojy[c] = oj.y, b.ojz[c] = oj.z;
      b.dvx[c] = dv.x, b.dvy[c] = dv.y, b.dvz[c] = dv.z;
      b.wix[c] = wi.x, b.wiy[c] = wi.y, b.wiz[c] = wi.z;
      b.wjx[c] = wj.x, b.wjy[c] = wj.y, b.wjz[c] = wj.z;
      put_params_and_spring(b, c, p, spring);
      // Sliding when the spring after the step carries the capped force.
      const double cap = p.mu_s * std::max(0.0, dot(r.force, n));
      const double ft = norm(r.force - dot(r.force, n) * n);
      (std::abs(ft - cap) <= 1e-9 * std::max(cap, norm(r.force)) ? sliding : sticking)++;
    }
    b.n = kBatchCapacity;
    pad_batch(b);  // padding: copies, as the kernel expects
    hertz_mindlin_batch(b, dt, rolling);
    double worst_f = 0, worst_t = 0, worst_s = 0;
    int finite = 0;
    for (int c = 0; c < b.n; ++c) {
      const Reference& r = ref[c];
      finite += is_finite(r.force) && is_finite(Vec3{b.fx[c], b.fy[c], b.fz[c]});
      worst_f = std::max(worst_f, rel({b.fx[c], b.fy[c], b.fz[c]}, r.force, force_scale[c]));
      worst_t = std::max(worst_t, rel({b.tix[c], b.tiy[c], b.tiz[c]}, r.ti, torque_scale[c]));
      worst_t = std::max(worst_t, rel({b.tjx[c], b.tjy[c], b.tjz[c]}, r.tj, torque_scale[c]));
      worst_s = std::max(
          worst_s, rel({b.sx[c], b.sy[c], b.sz[c]}, r.spring, std::max(norm(r.spring), 1e-30)));
    }
    // The stated bound: 1e-9 of the contact's own force (torque, spring) scale. Measured
    // (AVX-512, FMA): about 1e-13 at overlaps of 1e-12 R, where F_n cancels against the
    // damping and the lever's middle-of-overlap point is formed differently; 1e-16 elsewhere.
    EXPECT_LT(worst_f, 1e-9) << "rolling mode " << static_cast<int>(rolling);
    EXPECT_LT(worst_t, 1e-9) << "rolling mode " << static_cast<int>(rolling);
    EXPECT_LT(worst_s, 1e-9) << "rolling mode " << static_cast<int>(rolling);
    EXPECT_EQ(finite, b.n) << "every contact's force is finite (a NaN would hide in the max)";
    EXPECT_GT(sliding, 20) << "the set must exercise the Coulomb cap";
    EXPECT_GT(sticking, 20);
    std::printf(
        "rolling mode %d: worst relative error force %.2e torque %.2e spring %.2e "
        "(%d sliding, %d sticking)\n",
        static_cast<int>(rolling), worst_f, worst_t, worst_s, sliding, sticking);
  }
}

TEST(ContactBatch, WallBatchAgreesWithTheScalarWallKernelOnRandomContacts) {
  // The wall kernel's contact (contact_forces.cpp): a partner of infinite radius, the lever
  // to the middle of the overlap, the wall's own velocity, rolling with the body's spin.
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  const double dt = 1e-6;
  for (BatchRolling rolling : {BatchRolling::kNone, BatchRolling::kLiggghts, BatchRolling::kEdem}) {
    ContactBatch b;
    std::vector<Reference> ref;
    std::vector<double> scale;
    int sliding = 0;
    for (int c = 0; c < 200; ++c) {
      const double r = 2e-3 + 2e-3 * pos(rng);
      const double overlap = r * std::pow(10.0, -12 + 10.3 * pos(rng));
      const Vec3 dir{u(rng), u(rng), u(rng) + 1e-3};
      const Vec3 n = (1.0 / norm(dir)) * dir;
      const Vec3 x{u(rng) * 0.05, u(rng) * 0.05, u(rng) * 0.05};
      const bool clump = c % 2 == 1;
      const Vec3 com = clump ? x + 3e-3 * Vec3{u(rng), u(rng), u(rng)} : x;
      const Vec3 v{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)}, v_wall{0, 0, 0.05 * u(rng)};
      const Vec3 w = c % 4 == 0 ? Vec3{} : Vec3{20 * u(rng), 20 * u(rng), 20 * u(rng)};
      const double m = 1e-4 * (0.2 + pos(rng));
      const PairParams p =
          make_pair_params(1.45e10, 3.2e9, 0.23, 0.27, rolling == BatchRolling::kNone ? 0.0 : 0.05);
      const int kind = c % 3;
      const Vec3 spring0 = kind == 0   ? Vec3{}
                           : kind == 1 ? 1e-9 * Vec3{u(rng), u(rng), u(rng)}
                                       : overlap * Vec3{u(rng), u(rng), u(rng)};
      Vec3 spring = spring0;
      const Vec3 lever = (x - (r - 0.5 * overlap) * n) - com;
      const Vec3 v_rel = v + cross(w, lever) - v_wall;
      const ContactForce f = hertz_mindlin({n, overlap, v_rel, r, m}, p, dt, spring);
      Vec3 t = cross(lever, f.force);
      if (rolling != BatchRolling::kNone)
        t += rolling_torque_cdt(p.mu_r, f.normal_force,
                                rolling == BatchRolling::kLiggghts ? r : norm(lever), w);
      ref.push_back({f.force, t, {}, spring});
      scale.push_back(std::max(norm(f.force), 1e-30));
      const Vec3 o = x - com, dv = v - v_wall;
      b.dx[c] = n.x, b.dy[c] = n.y, b.dz[c] = n.z, b.overlap[c] = overlap;
      b.ri[c] = r, b.m_star[c] = m;
      b.oix[c] = o.x, b.oiy[c] = o.y, b.oiz[c] = o.z;
      b.dvx[c] = dv.x, b.dvy[c] = dv.y, b.dvz[c] = dv.z;
      b.wix[c] = w.x, b.wiy[c] = w.y, b.wiz[c] = w.z;
      put_params_and_spring(b, c, p, spring0);
      const double cap = p.mu_s * std::max(0.0, dot(f.force, n));
      sliding += std::abs(norm(f.force - dot(f.force, n) * n) - cap) <= 1e-9 * norm(f.force);
    }
    b.n = 200;
    pad_batch(b);
    hertz_mindlin_wall_batch(b, dt, rolling);
    double worst_f = 0, worst_t = 0, worst_s = 0;
    for (int c = 0; c < b.n; ++c) {
      const Reference& r = ref[c];
      ASSERT_TRUE(is_finite(Vec3{b.fx[c], b.fy[c], b.fz[c]})) << c;
      worst_f = std::max(worst_f, rel({b.fx[c], b.fy[c], b.fz[c]}, r.force, scale[c]));
      worst_t = std::max(worst_t, rel({b.tix[c], b.tiy[c], b.tiz[c]}, r.ti, scale[c] * 1e-2));
      worst_s = std::max(
          worst_s, rel({b.sx[c], b.sy[c], b.sz[c]}, r.spring, std::max(norm(r.spring), 1e-30)));
    }
    // The pair batch's bound: 1e-9 of the contact's own force (torque: force x 10 mm).
    EXPECT_LT(worst_f, 1e-9) << "rolling mode " << static_cast<int>(rolling);
    EXPECT_LT(worst_t, 1e-9) << "rolling mode " << static_cast<int>(rolling);
    EXPECT_LT(worst_s, 1e-9) << "rolling mode " << static_cast<int>(rolling);
    EXPECT_GT(sliding, 20) << "the set must exercise the Coulomb cap";
    EXPECT_GT(b.n - sliding, 10) << "and sticking contacts";
    std::printf(
        "wall batch, rolling mode %d: worst relative error force %.2e torque %.2e spring "
        "%.2e (%d sliding)\n",
        static_cast<int>(rolling), worst_f, worst_t, worst_s, sliding);
  }
}

/// A pre-stressed cubic lattice of 7 x 10 x 10 spheres of 2.5 mm in a closed box, neighbours
/// overlapping by 1 um (about 1,900 contacts), shaken by random velocities and spins, stepped
/// with the given kernel. Every second body is a clump (a one-sphere template whose centre of mass
/// sits 0.3 mm off the sphere centre), so the general levers are exercised too.
System run_bed(PairKernel kernel, int threads, int steps, bool two_materials = false) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  Settings s;
  s.pair_kernel = kernel;
  System sys(s, testing::study_materials());
  const double r = 2.5e-3, h = 2 * r - 1e-6;
  // A closed box pressing 0.5 um into the outer spheres keeps the lattice loaded.
  const double e = 0.5e-6, top[3] = {9 * h + r - e, 9 * h + r - e, 6 * h + 2 * r - e};
  for (int a = 0; a < 3; ++a) {
    Wall lo, hi;
    lo.material = hi.material = 1;
    Vec3 n{};
    (a == 0 ? n.x : a == 1 ? n.y : n.z) = 1.0;
    lo.normal = n;
    lo.point = (a == 2 ? e : -r + e) * n;
    hi.normal = -1.0 * n;
    hi.point = top[a] * n;
    lo.name = "lo" + std::to_string(a);
    hi.name = "hi" + std::to_string(a);
    sys.add_wall(lo);
    sys.add_wall(hi);
  }
  BodyTemplate t;
  t.centers = {{0.3e-3, 0, 0}};
  t.radii = {r};
  t.has_mass_properties = true;
  const double m = 2700.0 * 4.0 / 3.0 * std::acos(-1.0) * r * r * r;
  t.mass.volume = m / 2700.0;
  t.mass.mass = m;
  t.mass.center_of_mass = {0, 0, 0};
  const double i0 = 0.4 * m * r * r;
  t.mass.inertia = {i0, 0, 0, 0, 1.1 * i0, 0, 0, 0, 1.2 * i0};
  const int tmpl = sys.add_template(t);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int k = 0;
  for (int z = 0; z < 7; ++z)
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x, ++k) {
        const Vec3 p{h * x, h * y, r + h * z};
        const Vec3 v{0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng)};
        const Vec3 w{30 * u(rng), 30 * u(rng), 30 * u(rng)};
        // With two materials every seventh body is steel, so that batches hold contacts of
        // three material pairs (the filler's shared-parameter hint broken and back-filled).
        const int material = two_materials && k % 7 == 3 ? 1 : 0;
        if (k % 2)  // the sphere of the clump at the lattice site: its COM 0.3 mm off
          sys.add_clump(tmpl, material, {p - Vec3{0.3e-3, 0, 0}, {}, v, w});
        else
          sys.add_sphere(r, material, {p, {}, v, w});
      }
  sys.initialize();
  sys.step(steps);
  return sys;
}

TEST(ContactBatch, StepAgreesWithTheScalarKernelAndIgnoresTheThreadCount) {
  const System scalar = run_bed(PairKernel::kScalar, 1, 1000);
  const System batch1 = run_bed(PairKernel::kBatch, 1, 1000);
  ASSERT_EQ(scalar.n_bodies(), 700);
  ASSERT_GT(scalar.n_pair_contacts(), 1000) << "the lattice must stay in contact";
  // The same motion to rounding after 1000 steps of an impact-and-settle transient.
  double worst = 0;
  for (int b = 0; b < scalar.n_bodies(); ++b)
    worst = std::max(worst, norm(batch1.body_position()[b] - scalar.body_position()[b]));
  EXPECT_LT(worst, 1e-9) << "largest position difference [m]";
  std::printf("batch vs scalar after 1000 steps: largest position difference %.2e m\n", worst);
#ifdef _OPENMP
  const System batch2 = run_bed(PairKernel::kBatch, 2, 1000);
  omp_set_num_threads(omp_get_num_procs());
  for (int b = 0; b < batch1.n_bodies(); ++b) {
    EXPECT_EQ(batch1.body_position()[b].x, batch2.body_position()[b].x) << "body " << b;
    EXPECT_EQ(batch1.body_position()[b].z, batch2.body_position()[b].z) << "body " << b;
    EXPECT_EQ(batch1.body_angular_velocity()[b].y, batch2.body_angular_velocity()[b].y);
  }
#endif
}

TEST(ContactBatch, StepWithTwoParticleMaterialsAgreesWithTheScalarKernel) {
  const System scalar = run_bed(PairKernel::kScalar, 1, 500, true);
  const System batch = run_bed(PairKernel::kBatch, 1, 500, true);
  ASSERT_GT(scalar.n_pair_contacts(), 1000);
  double worst = 0;
  for (int b = 0; b < scalar.n_bodies(); ++b)
    worst = std::max(worst, norm(batch.body_position()[b] - scalar.body_position()[b]));
  EXPECT_LT(worst, 1e-9) << "largest position difference [m]";
}

}  // namespace
}  // namespace dem

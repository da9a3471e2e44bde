#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "dem/parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif
#include "dem/rolling_friction.hpp"

namespace dem {
namespace {

/// Bodies per reduction block: wall forces are summed per block, then over blocks in order,
/// so the sum does not depend on how blocks are shared among threads.
constexpr int kBlock = 256;

/// Everything the pair kernel reads and writes, as raw pointers marked non-aliasing, so the
/// compiler keeps them in registers across the stores of the loop instead of reloading
/// every vector's data pointer.
struct PairKernelData {
  const int32_t* __restrict start;
  const int32_t* __restrict pj;
  uint8_t* __restrict active;
  Vec3* __restrict spring;
  const int32_t* __restrict slot;
  Vec3* __restrict jside_force;
  Vec3* __restrict jside_torque;
  Vec3* __restrict row_force;
  Vec3* __restrict row_torque;
  const Vec3* __restrict x;
  const double* __restrict rad;
  const int32_t* __restrict body;
  const int32_t* __restrict mat;
  const Vec3* __restrict com;
  const Vec3* __restrict vel;
  const Vec3* __restrict omega;
  const double* __restrict mass;
  const uint8_t* __restrict single;
  const uint8_t* __restrict fixed;
};

/// Effective mass of a pair [kg]: m_i m_j / (m_i + m_j), or the moving body's mass against
/// a fixed body (an infinite mass).
inline double pair_effective_mass(double mi, double mj, bool fixed_i, bool fixed_j) {
  if (fixed_i) return mj;
  if (fixed_j) return mi;
  return mi * mj / (mi + mj);
}

/// Effective mass of a body of mass m against a wall of mass M (0 = infinite) [kg].
inline double wall_effective_mass(double m, double wall_mass) {
  return wall_mass > 0.0 ? m * wall_mass / (m + wall_mass) : m;
}

/// Calls f(i, j, k, d, dist, sum) for every pair k = (i, j) of the list whose spheres overlap
/// (d = x_i - x_j, dist = |d| < sum = R_i + R_j [m]), in list order. For the diagnostics
/// (records, energy, time-step check), never for the force kernel.
template <class F>
void for_each_touching_pair(const NeighbourList& nl, const SphereArrays& spheres, F&& f) {
  const int n = spheres.size();
  const std::vector<int32_t>& start = nl.pair_start();
  for (int i = 0; i < n; ++i)
    for (int k = start[i]; k < start[i + 1]; ++k) {
      const int j = nl.pair_j()[k];
      const Vec3 d = spheres.position[i] - spheres.position[j];
      const double sum = spheres.radius[i] + spheres.radius[j];
      const double dist = norm(d);
      if (dist >= sum) continue;
      f(i, j, k, d, dist, sum);
    }
}

/// Calls f(s, slot, w, gap) for every wall candidate `slot` (wall w) that sphere s overlaps,
/// in list order.
template <class F>
void for_each_touching_wall(const NeighbourList& nl, const SphereArrays& spheres,
                            const std::vector<Wall>& walls, F&& f) {
  const std::vector<int32_t>& wall_start = nl.wall_start();
  for (int s = 0; s < spheres.size(); ++s)
    for (int slot = wall_start[s]; slot < wall_start[s + 1]; ++slot) {
      const int w = nl.wall_id()[slot];
      const WallGap gap = wall_gap(walls[w], spheres.position[s], spheres.radius[s]);
      if (gap.overlap <= 0.0) continue;
      f(s, slot, w, gap);
    }
}

/// A list entry whose contact just ended: its history and j-side outputs go back to zero.
inline void end_contact(const PairKernelData& d, int k) {
  d.active[k] = 0;
  d.spring[k] = {};
  d.jside_force[d.slot[k]] = {};
  d.jside_torque[d.slot[k]] = {};
}

// Rows downward: both pair kernels walk the rows from the last sphere to the first. A row of i
// holds j > i, so its j side (the sphere's centre, radius, body, material and the body's
// velocities) was read a few rows before as the i side of row j and is still in cache, where
// walking upward makes it the first touch of j in the step: a miss to memory for every sphere once
// the bed outgrows the cache (10^6 spheres: the pair time -16 %). Each row's sums and each pair's
// outputs do not depend on the order the rows are walked in, so neither do the results (bitwise).

/// Entries of a row sifted at a time by sift().
inline constexpr int kSift = 64;

/// Sifts list entries [k0, k1) (k1 - k0 <= kSift) of the row of sphere i (at xi, radius ri)
/// without branches: about half the entries are near misses inside the skin, and a branch on
/// each mispredicts often. Sets every entry's `active` flag, ends the contacts that just
/// ended (end_contact) and writes the touching entries to `touch`; returns their count.
inline int sift(const PairKernelData& d, const Vec3& xi, double ri, int k0, int k1,
                int32_t* touch) {
  int32_t ended[kSift];
  int n_touch = 0, n_ended = 0;
  for (int k = k0; k < k1; ++k) {
    const Vec3 dij = xi - d.x[d.pj[k]];
    const double sum = ri + d.rad[d.pj[k]];
    const int on = norm2(dij) < sum * sum;
    const int was = d.active[k];
    d.active[k] = static_cast<uint8_t>(on);
    touch[n_touch] = k;
    n_touch += on;
    ended[n_ended] = k;
    n_ended += was & (on ^ 1);
  }
  for (int e = 0; e < n_ended; ++e) end_contact(d, ended[e]);
  return n_touch;
}

template <class Model>
void pair_kernel(const PairKernelData& d, int n, const MaterialTable& materials, double dt,
                 bool liggghts_rolling) {
  const int32_t* __restrict start = d.start;
  const int32_t* __restrict pj = d.pj;
  Vec3* __restrict spring = d.spring;
  const int32_t* __restrict slot = d.slot;
  Vec3* __restrict jside_force = d.jside_force;
  Vec3* __restrict jside_torque = d.jside_torque;
  Vec3* __restrict row_force = d.row_force;
  Vec3* __restrict row_torque = d.row_torque;
  const Vec3* __restrict x = d.x;
  const double* __restrict rad = d.rad;
  const int32_t* __restrict body = d.body;
  const int32_t* __restrict mat = d.mat;
  const Vec3* __restrict com = d.com;
  const Vec3* __restrict vel = d.vel;
  const Vec3* __restrict omega = d.omega;
  const double* __restrict mass = d.mass;
  const uint8_t* __restrict single = d.single;
  const uint8_t* __restrict fixed = d.fixed;
  // Rows of the half list: each row's pairs are written only by the thread that owns i.
  // Walked from the last row to the first (rows downward, above).
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (int r = 0; r < n; ++r) {
    const int i = n - 1 - r;
    const int k_end = start[i + 1];
    Vec3 row_f{}, row_t{};
    const Vec3 xi = x[i];
    const double ri = rad[i];
    const int bi = body[i];
    const int mat_i = mat[i];
    int32_t touch[kSift];
    for (int k0 = start[i]; k0 < k_end; k0 += kSift) {
      const int n_touch = sift(d, xi, ri, k0, std::min(k_end, k0 + kSift), touch);
      for (int t = 0; t < n_touch; ++t) {
        const int k = touch[t];
        const int j = pj[k];
        const Vec3 dij = xi - x[j];
        const double rj = rad[j];
        const double sum = ri + rj;
        const double dist2 = norm2(dij);
        const double dist = std::sqrt(dist2);
        const Vec3 nrm = (1.0 / dist) * dij;
        const double overlap = sum - dist;
        const int bj = body[j];
        const double arm_i = ri - 0.5 * overlap, arm_j = rj - 0.5 * overlap;
        const Vec3 wi = omega[bi], wj = omega[bj];
        const double mi = mass[bi], mj = mass[bj];
        const PairParams& p = materials.pair(mat_i, mat[j]);
        Vec3 v_rel, lever_i, lever_j;
        const bool spheres = single[i] & single[j];
        if (spheres) {
          // Both bodies are plain spheres: levers lie along the normal, lever_i = -arm_i n and
          // lever_j = arm_j n, so w x lever needs one cross product for both.
          v_rel = (vel[bi] - vel[bj]) - cross(arm_i * wi + arm_j * wj, nrm);
        } else {
          const Vec3 c = x[j] + arm_j * nrm;  // middle of the overlap
          lever_i = c - com[bi];
          lever_j = c - com[bj];
          v_rel = (vel[bi] + cross(wi, lever_i)) - (vel[bj] + cross(wj, lever_j));
        }
        const ContactKinematics kin{nrm, overlap, v_rel, ri * rj / sum,
                                    pair_effective_mass(mi, mj, fixed[bi], fixed[bj])};
        const ContactForce f = Model::force(kin, p, dt, spring[k]);
        Vec3 ti, tj;
        if (spheres) {
          // lever_i x F = -arm_i n x F; lever_j x -F = -arm_j n x F
          const Vec3 nf = cross(nrm, f.force);
          ti = -arm_i * nf;
          tj = -arm_j * nf;
        } else {
          ti = cross(lever_i, f.force);
          tj = cross(lever_j, -f.force);
        }
        if (p.mu_r > 0.0) {
          if (liggghts_rolling) {
            const Vec3 roll = rolling_torque_cdt(p.mu_r, f.normal_force, kin.r_star, wi - wj);
            ti += roll;
            tj -= roll;
          } else {
            const double li = spheres ? arm_i : norm(lever_i), lj = spheres ? arm_j : norm(lever_j);
            ti += rolling_torque_cdt(p.mu_r, f.normal_force, li, wi);
            tj += rolling_torque_cdt(p.mu_r, f.normal_force, lj, wj);
          }
        }
        row_f += f.force;
        row_t += ti;
        // The j side goes to the slot its body reads in order; zero when not in contact.
        jside_force[slot[k]] = -f.force;
        jside_torque[slot[k]] = tj;
      }
    }
    row_force[i] = row_f;
    row_torque[i] = row_t;
  }
}

/// The batch kernel's write-back: each contact's spring, its j side to its slot, and its i
/// side added to its row in list order (the scalar kernel's order of summation).
void write_back(const PairKernelData& d, const ContactBatch& b) {
  for (int c = 0; c < b.n; ++c) {
    const int k = b.pair[c], i = b.row[c];
    d.spring[k] = {b.sx[c], b.sy[c], b.sz[c]};
    const Vec3 f{b.fx[c], b.fy[c], b.fz[c]};
    d.jside_force[d.slot[k]] = -f;
    d.jside_torque[d.slot[k]] = {b.tjx[c], b.tjy[c], b.tjz[c]};
    d.row_force[i] += f;
    d.row_torque[i] += Vec3{b.tix[c], b.tiy[c], b.tiz[c]};
  }
}

/// An empty pair batch: every lane so far has zero offsets and the same parameters (the
/// filler clears the hints at the first lane that breaks them).
inline void start_batch(ContactBatch& b) {
  b.n = 0;
  b.offsets_zero = true;
  b.params_uniform = true;
}

/// Lane c's offsets oi, oj; at the first lane with offsets the earlier ones are set to zero.
inline void put_offsets(ContactBatch& b, int c, const Vec3& oi, const Vec3& oj) {
  if (b.offsets_zero) {
    b.offsets_zero = false;
    for (int e = 0; e < c; ++e)
      b.oix[e] = b.oiy[e] = b.oiz[e] = b.ojx[e] = b.ojy[e] = b.ojz[e] = 0.0;
  }
  b.oix[c] = oi.x;
  b.oiy[c] = oi.y;
  b.oiz[c] = oi.z;
  b.ojx[c] = oj.x;
  b.ojy[c] = oj.y;
  b.ojz[c] = oj.z;
}

/// Lane c's pair parameters.
inline void put_params(ContactBatch& b, int c, const PairParams& p) {
  b.e_star[c] = p.e_star;
  b.g_star[c] = p.g_star;
  b.beta[c] = p.beta;
  b.mu_s[c] = p.mu_s;
  b.mu_r[c] = p.mu_r;
  b.ratio[c] = p.stiffness_ratio_sqrt;
}

/// Evaluates the batch and writes it back; the padding lanes repeat the last contact.
void flush(const PairKernelData& d, ContactBatch& b, double dt, BatchRolling rolling) {
  if (b.n == 0) return;
  pad_batch(b);
  hertz_mindlin_batch(b, dt, rolling);
  write_back(d, b);
  b.n = 0;
}

/// The pair kernel with the batch law: each thread walks its own contiguous rows, gathers
/// every touching pair's inputs into its batch (the near misses are handled here, as in the
/// scalar kernel) and evaluates full batches with SIMD.
void pair_kernel_batched(const PairKernelData& d, int n, const MaterialTable& materials, double dt,
                         BatchRolling rolling,
                         std::vector<std::unique_ptr<ContactBatch>>& batches) {
  const int32_t* __restrict start = d.start;
  const int32_t* __restrict pj = d.pj;
  const Vec3* __restrict x = d.x;
  const double* __restrict rad = d.rad;
  const int32_t* __restrict body = d.body;
  const int32_t* __restrict mat = d.mat;
  const Vec3* __restrict com = d.com;
  const Vec3* __restrict vel = d.vel;
  const Vec3* __restrict omega = d.omega;
  const double* __restrict mass = d.mass;
  const uint8_t* __restrict fixed = d.fixed;
#pragma omp parallel if (n >= kParallelMin)
  {
    int t = 0, nt = 1;
#ifdef _OPENMP
    t = omp_get_thread_num();
    nt = omp_get_num_threads();
#endif
    const int lo = static_cast<int>(static_cast<long>(n) * t / nt);
    const int hi = static_cast<int>(static_cast<long>(n) * (t + 1) / nt);
    ContactBatch& b = *batches[t];
    start_batch(b);
    const PairParams* uniform_params = nullptr;
    for (int i = lo; i < hi; ++i) {
      d.row_force[i] = {};
      d.row_torque[i] = {};
    }
    int32_t touch[kSift];
    for (int i = hi - 1; i >= lo; --i) {  // rows downward (above)
      const Vec3 xi = x[i];
      const double ri = rad[i];
      const int bi = body[i];
      const int mat_i = mat[i];
      const uint8_t single_i = d.single[i];
      for (int k0 = start[i]; k0 < start[i + 1]; k0 += kSift) {
        const int n_touch = sift(d, xi, ri, k0, std::min(start[i + 1], k0 + kSift), touch);
        for (int t = 0; t < n_touch; ++t) {
          const int k = touch[t];
          const int j = pj[k];
          const Vec3 dij = xi - x[j];
          const double rj = rad[j];
          const double dist2 = norm2(dij);
          const int bj = body[j];
          const int c = b.n;
          b.pair[c] = k;
          b.row[c] = i;
          b.dx[c] = dij.x;
          b.dy[c] = dij.y;
          b.dz[c] = dij.z;
          b.dist2[c] = dist2;
          b.ri[c] = ri;
          b.rj[c] = rj;
          b.m_star[c] = pair_effective_mass(mass[bi], mass[bj], fixed[bi], fixed[bj]);
          if (!(single_i & d.single[j])) {
            put_offsets(b, c, xi - com[bi], x[j] - com[bj]);
          } else if (!b.offsets_zero) {
            put_offsets(b, c, {}, {});
          }
          const Vec3 dv = vel[bi] - vel[bj], wi = omega[bi], wj = omega[bj];
          b.dvx[c] = dv.x;
          b.dvy[c] = dv.y;
          b.dvz[c] = dv.z;
          b.wix[c] = wi.x;
          b.wiy[c] = wi.y;
          b.wiz[c] = wi.z;
          b.wjx[c] = wj.x;
          b.wjy[c] = wj.y;
          b.wjz[c] = wj.z;
          const PairParams& p = materials.pair(mat_i, mat[j]);
          if (c == 0) {
            uniform_params = &p;
            b.uniform = {p.e_star, p.g_star, p.beta, p.mu_s, p.mu_r, p.stiffness_ratio_sqrt};
          } else if (&p != uniform_params) {
            if (b.params_uniform) {  // the first lane with other parameters: fill the rest
              for (int e = 0; e < c; ++e) put_params(b, e, *uniform_params);
              b.params_uniform = false;
            }
            put_params(b, c, p);
          } else if (!b.params_uniform) {
            put_params(b, c, p);
          }
          const Vec3 sp = d.spring[k];
          b.sx[c] = sp.x;
          b.sy[c] = sp.y;
          b.sz[c] = sp.z;
          if (++b.n == kBatchCapacity) {
            flush(d, b, dt, rolling);
            start_batch(b);
          }
        }
      }
    }
    flush(d, b, dt, rolling);
  }
}

/// Everything the gather reads and writes besides the walls and materials.
struct GatherData {
  const Vec3* row_force;
  const Vec3* row_torque;
  const int32_t* body_ref_start;
  const Vec3* jside_force;
  const Vec3* jside_torque;
  const int32_t* wall_start;
  const int32_t* wall_id;
  Vec3* wall_spring;
  Vec3* wall_contact_force;
  Vec3* block_wall;
};

/// Body b's gravity, then its spheres' row totals, then its j-side slots, in that order.
inline void body_sums(const GatherData& d, const BodyArrays& bodies, int b, const Vec3& g, Vec3& f,
                      Vec3& t) {
  const int first = bodies.first_sphere[b], last = first + bodies.n_spheres[b];
  Vec3 sf = bodies.mass[b] * g, st{};
  for (int s = first; s < last; ++s) {
    sf += d.row_force[s];
    st += d.row_torque[s];
  }
  for (int r = d.body_ref_start[b]; r < d.body_ref_start[b + 1]; ++r) {
    sf += d.jside_force[r];
    st += d.jside_torque[r];
  }
  f = sf;
  t = st;
}

template <class Model>
void gather_kernel(const GatherData& d, const SphereArrays& spheres, BodyArrays& bodies,
                   const std::vector<Wall>& walls, const MaterialTable& materials,
                   const ContactSetup& setup, int n_blocks) {
  const int nb = bodies.size();
  const int nw = static_cast<int>(walls.size());
  const double dt = setup.dt;
  const Vec3 g = setup.gravity;
  const bool liggghts_rolling = setup.rolling == RollingModel::kLiggghtsCdt;
  std::fill(d.block_wall, d.block_wall + static_cast<std::size_t>(n_blocks) * nw, Vec3{});
#pragma omp parallel for schedule(static) if (nb >= kParallelMin)
  for (int blk = 0; blk < n_blocks; ++blk) {
    const int b_end = std::min(nb, (blk + 1) * kBlock);
    for (int b = blk * kBlock; b < b_end; ++b) {
      const int first = bodies.first_sphere[b], last = first + bodies.n_spheres[b];
      Vec3 f, t;
      body_sums(d, bodies, b, g, f, t);
      // Wall kernel: the wall is a partner of infinite mass and radius.
      const Vec3 com = bodies.position[b], v = bodies.velocity[b], w = bodies.angular_velocity[b];
      const double m = bodies.mass[b];
      for (int s = first; s < last; ++s) {
        const Vec3 x = spheres.position[s];
        const double r = spheres.radius[s];
        for (int slot = d.wall_start[s]; slot < d.wall_start[s + 1]; ++slot) {
          const int wi = d.wall_id[slot];
          const Wall& wall = walls[wi];
          const WallGap gap = wall_gap(wall, x, r);
          if (gap.overlap <= 0.0) {
            d.wall_spring[slot] = {};
            d.wall_contact_force[slot] = {};
            continue;
          }
          const Vec3 c = x - (r - 0.5 * gap.overlap) * gap.normal;
          const Vec3 lever = c - com;
          const Vec3 v_rel = v + cross(w, lever) - wall.velocity;
          const ContactKinematics kin{gap.normal, gap.overlap, v_rel, r,
                                      wall_effective_mass(m, wall.mass)};
          const PairParams& p = materials.pair(spheres.material[s], wall.material);
          const ContactForce cf = Model::force(kin, p, dt, d.wall_spring[slot]);
          d.wall_contact_force[slot] = cf.force;
          f += cf.force;
          t += cross(lever, cf.force);
          if (p.mu_r > 0.0) {
            const double arm = liggghts_rolling ? r : norm(lever);
            t += rolling_torque_cdt(p.mu_r, cf.normal_force, arm, w);
          }
          d.block_wall[static_cast<std::size_t>(blk) * nw + wi] -= cf.force;
        }
      }
      bodies.force[b] = f;
      bodies.torque[b] = t;
    }
  }
}

/// The gather with the wall contacts through the batch law (Hertz-Mindlin, batch kernel):
/// per block of bodies, each body's own sums first, then its touching wall candidates
/// evaluated in batches and added in candidate order, so a body's sum has one fixed order.
void gather_kernel_batched(const GatherData& d, const SphereArrays& spheres, BodyArrays& bodies,
                           const std::vector<Wall>& walls, const MaterialTable& materials,
                           const ContactSetup& setup, int n_blocks, BatchRolling rolling,
                           std::vector<std::unique_ptr<ContactBatch>>& batches) {
  const int nb = bodies.size();
  const int nw = static_cast<int>(walls.size());
  const double dt = setup.dt;
  const Vec3 g = setup.gravity;
  std::fill(d.block_wall, d.block_wall + static_cast<std::size_t>(n_blocks) * nw, Vec3{});
  // Results back in the order the contacts were added: spring, force on the wall, body sums.
  auto flush_walls = [&](ContactBatch& b, int blk) {
    if (b.n == 0) return;
    pad_batch(b);
    hertz_mindlin_wall_batch(b, dt, rolling);
    for (int c = 0; c < b.n; ++c) {
      const int slot = b.pair[c], body = b.row[c];
      const Vec3 f{b.fx[c], b.fy[c], b.fz[c]};
      d.wall_spring[slot] = {b.sx[c], b.sy[c], b.sz[c]};
      d.wall_contact_force[slot] = f;
      bodies.force[body] += f;
      bodies.torque[body] += Vec3{b.tix[c], b.tiy[c], b.tiz[c]};
      d.block_wall[static_cast<std::size_t>(blk) * nw + d.wall_id[slot]] -= f;
    }
    b.n = 0;
  };
#pragma omp parallel for schedule(static) if (nb >= kParallelMin)
  for (int blk = 0; blk < n_blocks; ++blk) {
    int thread = 0;
#ifdef _OPENMP
    thread = omp_get_thread_num();
#endif
    ContactBatch& b = *batches[thread];
    b.n = 0;
    b.offsets_zero = false;  // wall lanes fill every array
    b.params_uniform = false;
    const int b_end = std::min(nb, (blk + 1) * kBlock);
    for (int body = blk * kBlock; body < b_end; ++body) {
      const int first = bodies.first_sphere[body], last = first + bodies.n_spheres[body];
      body_sums(d, bodies, body, g, bodies.force[body], bodies.torque[body]);
      const Vec3 com = bodies.position[body], v = bodies.velocity[body];
      const Vec3 w = bodies.angular_velocity[body];
      const double m = bodies.mass[body];
      for (int s = first; s < last; ++s) {
        for (int slot = d.wall_start[s]; slot < d.wall_start[s + 1]; ++slot) {
          const Wall& wall = walls[d.wall_id[slot]];
          const Vec3 x = spheres.position[s];
          const double r = spheres.radius[s];
          const WallGap gap = wall_gap(wall, x, r);
          if (gap.overlap <= 0.0) {
            d.wall_spring[slot] = {};
            d.wall_contact_force[slot] = {};
            continue;
          }
          const int c = b.n;
          b.pair[c] = slot;
          b.row[c] = body;
          b.dx[c] = gap.normal.x;
          b.dy[c] = gap.normal.y;
          b.dz[c] = gap.normal.z;
          b.overlap[c] = gap.overlap;
          b.ri[c] = r;
          b.m_star[c] = wall_effective_mass(m, wall.mass);
          const Vec3 o = x - com, dv = v - wall.velocity;
          b.oix[c] = o.x;
          b.oiy[c] = o.y;
          b.oiz[c] = o.z;
          b.dvx[c] = dv.x;
          b.dvy[c] = dv.y;
          b.dvz[c] = dv.z;
          b.wix[c] = w.x;
          b.wiy[c] = w.y;
          b.wiz[c] = w.z;
          put_params(b, c, materials.pair(spheres.material[s], wall.material));
          const Vec3 sp = d.wall_spring[slot];
          b.sx[c] = sp.x;
          b.sy[c] = sp.y;
          b.sz[c] = sp.z;
          if (++b.n == kBatchCapacity) flush_walls(b, blk);
        }
      }
    }
    flush_walls(b, blk);
  }
}

/// How rolling friction enters the batch kernels: none when no interaction has it.
BatchRolling batch_rolling(const MaterialTable& materials, bool liggghts) {
  bool rolling = false;
  for (int a = 0; a < materials.size(); ++a)
    for (int b = 0; b < materials.size(); ++b)
      rolling = rolling || (materials.has_interaction(a, b) && materials.pair(a, b).mu_r > 0.0);
  return !rolling ? BatchRolling::kNone : liggghts ? BatchRolling::kLiggghts : BatchRolling::kEdem;
}

}  // namespace

void ContactForces::ensure_batches() {
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  // Made once (the first step, or when the thread count grows), never inside the loop.
  std::vector<std::unique_ptr<ContactBatch>>& batches = scratch_.batches;
  while (static_cast<int>(batches.size()) < threads)
    batches.push_back(std::make_unique<ContactBatch>());
}

void ContactForces::configure(const ContactSetup& setup, int n_bodies, int n_walls) {
  setup_ = setup;
  n_blocks_ = (n_bodies + kBlock - 1) / kBlock;
  block_wall_.assign(static_cast<std::size_t>(n_blocks_) * n_walls, Vec3{});
  wall_force_.assign(n_walls, Vec3{});
}

void ContactForces::layout(const NeighbourList& nl, const SphereArrays& spheres, int n_bodies) {
  const std::size_t np = nl.n_pairs();
  const std::vector<int32_t>& pair_j = nl.pair_j();
  // The i side of each pair is summed per row in the kernel; the j side is gathered per
  // body through these references, in ascending pair order (a fixed order).
  body_ref_start_.assign(n_bodies + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++body_ref_start_[spheres.body[pair_j[k]] + 1];
  for (int b = 0; b < n_bodies; ++b) body_ref_start_[b + 1] += body_ref_start_[b];
  pair_slot_.resize(np);
  std::vector<int32_t>& fill = scratch_.fill;
  fill.assign(body_ref_start_.begin(), body_ref_start_.end() - 1);
  for (std::size_t k = 0; k < np; ++k) pair_slot_[k] = fill[spheres.body[pair_j[k]]]++;
  jside_force_.assign(np, Vec3{});
  jside_torque_.assign(np, Vec3{});
  row_force_.assign(spheres.size(), Vec3{});
  row_torque_.assign(spheres.size(), Vec3{});
  wall_contact_force_.assign(nl.wall_id().size(), Vec3{});
}

void ContactForces::pair_forces(NeighbourList& nl, const SphereArrays& spheres,
                                const BodyArrays& bodies, const MaterialTable& materials) {
  const PairKernelData d{nl.pair_start().data(),  nl.pair_j().data(),
                         nl.pair_active().data(), nl.pair_spring().data(),
                         pair_slot_.data(),       jside_force_.data(),
                         jside_torque_.data(),    row_force_.data(),
                         row_torque_.data(),      spheres.position.data(),
                         spheres.radius.data(),   spheres.body.data(),
                         spheres.material.data(), bodies.position.data(),
                         bodies.velocity.data(),  bodies.angular_velocity.data(),
                         bodies.mass.data(),      spheres.single.data(),
                         bodies.fixed.data()};
  const bool liggghts = setup_.rolling == RollingModel::kLiggghtsCdt;
  if (setup_.pair_kernel == PairKernel::kBatch && setup_.law == ContactLaw::kHertzMindlin) {
    ensure_batches();
    pair_kernel_batched(d, spheres.size(), materials, setup_.dt, batch_rolling(materials, liggghts),
                        scratch_.batches);
    return;
  }
  with_contact_model(setup_.law, [&](auto model) {
    pair_kernel<decltype(model)>(d, spheres.size(), materials, setup_.dt, liggghts);
  });
}

void ContactForces::gather(NeighbourList& nl, const SphereArrays& spheres, BodyArrays& bodies,
                           const std::vector<Wall>& walls, const MaterialTable& materials) {
  const GatherData d{row_force_.data(),   row_torque_.data(),      body_ref_start_.data(),
                     jside_force_.data(), jside_torque_.data(),    nl.wall_start().data(),
                     nl.wall_id().data(), nl.wall_spring().data(), wall_contact_force_.data(),
                     block_wall_.data()};
  if (setup_.pair_kernel == PairKernel::kBatch && setup_.law == ContactLaw::kHertzMindlin) {
    ensure_batches();
    const bool liggghts = setup_.rolling == RollingModel::kLiggghtsCdt;
    gather_kernel_batched(d, spheres, bodies, walls, materials, setup_, n_blocks_,
                          batch_rolling(materials, liggghts), scratch_.batches);
  } else {
    with_contact_model(setup_.law, [&](auto model) {
      gather_kernel<decltype(model)>(d, spheres, bodies, walls, materials, setup_, n_blocks_);
    });
  }
  const int nw = static_cast<int>(walls.size());
  for (int wi = 0; wi < nw; ++wi) {
    Vec3 sum{};
    for (int blk = 0; blk < n_blocks_; ++blk)
      sum += block_wall_[static_cast<std::size_t>(blk) * nw + wi];
    wall_force_[wi] = sum;
  }
}

std::vector<ContactRecord> ContactForces::records(const NeighbourList& nl,
                                                  const SphereArrays& spheres,
                                                  const std::vector<Wall>& walls) const {
  std::vector<ContactRecord> out;
  for_each_touching_pair(
      nl, spheres, [&](int i, int j, int k, const Vec3& d, double dist, double sum) {
        ContactRecord c;
        c.body_i = spheres.body[i];
        c.body_j = spheres.body[j];
        c.sphere_i = i;
        c.sphere_j = j;
        c.normal = (1.0 / dist) * d;
        c.overlap = sum - dist;
        c.point = spheres.position[j] + (spheres.radius[j] - 0.5 * c.overlap) * c.normal;
        c.force = -jside_force_[pair_slot_[k]];
        c.normal_force = dot(c.force, c.normal);
        c.tangential_force = norm(c.force - c.normal_force * c.normal);
        out.push_back(c);
      });
  for_each_touching_wall(nl, spheres, walls, [&](int s, int slot, int w, const WallGap& gap) {
    ContactRecord c;
    c.body_i = spheres.body[s];
    c.wall = w;
    c.sphere_i = s;
    c.normal = gap.normal;
    c.overlap = gap.overlap;
    c.point = spheres.position[s] - (spheres.radius[s] - 0.5 * gap.overlap) * gap.normal;
    c.force = wall_contact_force_[slot];
    c.normal_force = dot(c.force, c.normal);
    c.tangential_force = norm(c.force - c.normal_force * c.normal);
    out.push_back(c);
  });
  return out;
}

double ContactForces::elastic_energy(const NeighbourList& nl, const SphereArrays& spheres,
                                     const std::vector<Wall>& walls,
                                     const MaterialTable& materials) const {
  return with_contact_model(setup_.law, [&](auto model) {
    using Model = decltype(model);
    double e = 0.0;
    for_each_touching_pair(
        nl, spheres, [&](int i, int j, int k, const Vec3&, double dist, double sum) {
          const PairParams& p = materials.pair(spheres.material[i], spheres.material[j]);
          const double r_star = spheres.radius[i] * spheres.radius[j] / sum;
          const ContactEnergy ce = Model::energy(sum - dist, r_star, p, nl.pair_spring()[k]);
          e += ce.normal;
          e += ce.tangential;
        });
    for_each_touching_wall(nl, spheres, walls, [&](int s, int slot, int w, const WallGap& gap) {
      const PairParams& p = materials.pair(spheres.material[s], walls[w].material);
      const ContactEnergy ce =
          Model::energy(gap.overlap, spheres.radius[s], p, nl.wall_spring()[slot]);
      e += ce.normal;
      e += ce.tangential;
    });
    return e;
  });
}

double StiffestContact::critical_dt() const {
  return found ? 2.0 * std::sqrt(effective_mass / normal_stiffness) : 0.0;
}

StiffestContact ContactForces::stiffest_contact(const NeighbourList& nl,
                                                const SphereArrays& spheres,
                                                const BodyArrays& bodies,
                                                const std::vector<Wall>& walls,
                                                const MaterialTable& materials) const {
  return with_contact_model(setup_.law, [&](auto model) {
    using Model = decltype(model);
    StiffestContact best;
    double best_ratio = 0.0;  // k_n / m*
    auto offer = [&](double k, double m, double overlap, int i, int j, int w) {
      if (!(k > 0.0) || k / m <= best_ratio) return;
      best_ratio = k / m;
      best = {true, k, m, overlap, i, j, w};
    };
    for_each_touching_pair(
        nl, spheres, [&](int i, int j, int, const Vec3&, double dist, double sum) {
          const int bi = spheres.body[i], bj = spheres.body[j];
          if (bodies.fixed[bi] && bodies.fixed[bj]) return;  // nothing moves
          const PairParams& p = materials.pair(spheres.material[i], spheres.material[j]);
          const double r_star = spheres.radius[i] * spheres.radius[j] / sum;
          offer(Model::normal_stiffness(sum - dist, r_star, p),
                pair_effective_mass(bodies.mass[bi], bodies.mass[bj], bodies.fixed[bi],
                                    bodies.fixed[bj]),
                sum - dist, i, j, -1);
        });
    for_each_touching_wall(nl, spheres, walls, [&](int s, int, int w, const WallGap& gap) {
      const int b = spheres.body[s];
      if (bodies.fixed[b]) return;
      const PairParams& p = materials.pair(spheres.material[s], walls[w].material);
      offer(Model::normal_stiffness(gap.overlap, spheres.radius[s], p),
            wall_effective_mass(bodies.mass[b], walls[w].mass), gap.overlap, s, -1, w);
    });
    return best;
  });
}

ContactForces::WallResponse ContactForces::wall_response(int w, const NeighbourList& nl,
                                                         const SphereArrays& spheres,
                                                         const BodyArrays& bodies,
                                                         const std::vector<Wall>& walls,
                                                         const MaterialTable& materials) const {
  return with_contact_model(setup_.law, [&](auto model) {
    using Model = decltype(model);
    WallResponse r;
    const std::vector<int32_t>& wall_start = nl.wall_start();
    for (int s = 0; s < spheres.size(); ++s)
      for (int slot = wall_start[s]; slot < wall_start[s + 1]; ++slot) {
        if (nl.wall_id()[slot] != w) continue;
        const WallGap gap = wall_gap(walls[w], spheres.position[s], spheres.radius[s]);
        if (gap.overlap <= 0.0) continue;
        const PairParams& p = materials.pair(spheres.material[s], walls[w].material);
        const double m = wall_effective_mass(bodies.mass[spheres.body[s]], walls[w].mass);
        r.stiffness += Model::normal_stiffness(gap.overlap, spheres.radius[s], p);
        r.damping += Model::normal_damping(gap.overlap, spheres.radius[s], m, p);
      }
    return r;
  });
}

std::size_t ContactForces::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(row_force_) + bytes(row_torque_) + bytes(pair_slot_) + bytes(body_ref_start_) +
         bytes(jside_force_) + bytes(jside_torque_) + bytes(wall_contact_force_);
}

}  // namespace dem

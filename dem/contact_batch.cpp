// Hertz-Mindlin over a batch of contacts with Highway's run-time dispatch: this file is
// compiled once per instruction set (foreach_target.h) and HWY_DYNAMIC_DISPATCH picks the
// best the CPU runs.
#include "dem/contact_batch.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/contact_batch.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "dem/contact_hertz_mindlin.hpp"
#include "dem/simd_vec3-inl.h"

HWY_BEFORE_NAMESPACE();
namespace dem {
namespace HWY_NAMESPACE {

/// Constant directional torque -mu_r F_n lever w/|w| (rolling_torque_cdt), lane-wise; zero
/// where w = 0, F_n <= 0 or mu_r <= 0.
HWY_INLINE V3 rolling(D d, V mu_r, V f_n, V lever, const V3& w) {
  const V zero = hn::Zero(d);
  const V w2 = dot(w, w);
  const auto on = hn::And(hn::And(hn::Gt(w2, zero), hn::Gt(f_n, zero)), hn::Gt(mu_r, zero));
  const V safe = hn::IfThenElse(on, w2, hn::Set(d, 1.0));
  const V s =
      hn::IfThenElseZero(on, hn::Div(hn::Neg(hn::Mul(hn::Mul(mu_r, f_n), lever)), hn::Sqrt(safe)));
  return scale(s, w);
}

/// The batch law; kWall: sphere-wall contacts (hertz_mindlin_wall_batch), else pairs.
template <bool kWall>
HWY_INLINE void Batch(ContactBatch& b, double dt, int rolling_mode) {
  const D d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0), half = hn::Set(d, 0.5);
  const V vdt = hn::Set(d, dt);
  const V four_thirds = hn::Set(d, 4.0 / 3.0);
  const V damp_factor = hn::Set(d, -kTwoSqrtFiveSixths);
  // The filler's hints (ContactBatch): shared parameters broadcast, zero offsets not read.
  const bool offsets_zero = b.offsets_zero, uniform = b.params_uniform;
  const V u_e_star = hn::Set(d, b.uniform.e_star), u_g_star = hn::Set(d, b.uniform.g_star);
  const V u_beta = hn::Set(d, b.uniform.beta), u_mu_s = hn::Set(d, b.uniform.mu_s);
  const V u_mu_r = hn::Set(d, b.uniform.mu_r), u_ratio = hn::Set(d, b.uniform.ratio);
  auto param = [&](const double* a, V u, int c) { return uniform ? u : hn::LoadU(d, a + c); };
  for (int c = 0; c < b.n; c += lanes) {
    const V ri = hn::LoadU(d, b.ri + c);
    V3 n, lever_j, wj;
    V overlap, r_star;
    if constexpr (kWall) {
      n = load3(d, b.dx, b.dy, b.dz, c);
      overlap = hn::LoadU(d, b.overlap + c);
      r_star = ri;
    } else {
      const V3 dij = load3(d, b.dx, b.dy, b.dz, c);
      const V dist = hn::Sqrt(hn::LoadU(d, b.dist2 + c));
      n = scale(hn::Div(one, dist), dij);
      const V rj = hn::LoadU(d, b.rj + c);
      const V sum = hn::Add(ri, rj);
      overlap = hn::Sub(sum, dist);
      const V arm_j = hn::NegMulAdd(half, overlap, rj);
      lever_j = add_scaled(offsets_zero ? V3{zero, zero, zero} : load3(d, b.ojx, b.ojy, b.ojz, c),
                           arm_j, n);
      wj = load3(d, b.wjx, b.wjy, b.wjz, c);
      r_star = hn::Div(hn::Mul(ri, rj), sum);
    }
    // Levers from each body's centre of mass to the middle of the overlap.
    const V arm_i = hn::NegMulAdd(half, overlap, ri);
    const V3 lever_i = sub(offsets_zero ? V3{zero, zero, zero} : load3(d, b.oix, b.oiy, b.oiz, c),
                           scale(arm_i, n));
    const V3 wi = load3(d, b.wix, b.wiy, b.wiz, c);
    V3 v_rel = add(load3(d, b.dvx, b.dvy, b.dvz, c), cross(wi, lever_i));
    if constexpr (!kWall) v_rel = sub(v_rel, cross(wj, lever_j));
    const V m_star = hn::LoadU(d, b.m_star + c);
    const V e_star = param(b.e_star, u_e_star, c), g_star = param(b.g_star, u_g_star, c);

    // hertz_mindlin(), lane-wise.
    const V a = hn::Sqrt(hn::Mul(r_star, overlap));
    const V s_n = hn::Mul(hn::Add(e_star, e_star), a);
    const V s_t = hn::Mul(hn::Mul(hn::Set(d, 8.0), g_star), a);
    const V v_n = dot(v_rel, n);
    const V3 v_t = add_scaled(v_rel, hn::Neg(v_n), n);
    const V f_elastic = hn::Mul(hn::Mul(hn::Mul(four_thirds, e_star), a), overlap);
    const V damp_n =
        hn::Mul(hn::Mul(damp_factor, param(b.beta, u_beta, c)), hn::Sqrt(hn::Mul(s_n, m_star)));
    const V damp_t = hn::Mul(damp_n, param(b.ratio, u_ratio, c));
    const V f_n = hn::NegMulAdd(damp_n, v_n, f_elastic);

    V3 spring = load3(d, b.sx, b.sy, b.sz, c);
    const V old_len2 = dot(spring, spring);
    const V3 in_plane = add_scaled(spring, hn::Neg(dot(spring, n)), n);
    const V new_len2 = dot(in_plane, in_plane);
    const auto rescale = hn::And(hn::Gt(old_len2, zero), hn::Gt(new_len2, zero));
    const V factor = hn::Sqrt(hn::Div(old_len2, hn::IfThenElse(rescale, new_len2, one)));
    spring =
        select(hn::Gt(old_len2, zero), select(rescale, scale(factor, in_plane), in_plane), spring);
    spring = add_scaled(spring, vdt, v_t);

    V3 f_t = sub(scale(hn::Neg(s_t), spring), scale(damp_t, v_t));
    const V cap = hn::Mul(param(b.mu_s, u_mu_s, c), hn::Max(f_n, zero));
    const V f_t2 = dot(f_t, f_t);
    const auto sliding = hn::Gt(f_t2, hn::Mul(cap, cap));
    const auto shrink = hn::And(sliding, hn::Gt(f_t2, zero));
    const V ratio = hn::Div(cap, hn::Sqrt(hn::IfThenElse(shrink, f_t2, one)));
    f_t = select(shrink, scale(ratio, f_t), f_t);
    const auto stiff = hn::Gt(s_t, zero);
    const V inv_st = hn::Div(hn::Set(d, -1.0), hn::IfThenElse(stiff, s_t, one));
    spring = select(sliding, select(stiff, scale(inv_st, f_t), V3{zero, zero, zero}), spring);

    const V3 force = add_scaled(f_t, f_n, n);
    V3 ti = cross(lever_i, force);
    if constexpr (kWall) {
      if (rolling_mode != 0) {
        const V mu_r = param(b.mu_r, u_mu_r, c);
        const V arm = rolling_mode == static_cast<int>(BatchRolling::kLiggghts)
                          ? r_star
                          : hn::Sqrt(dot(lever_i, lever_i));
        ti = add(ti, rolling(d, mu_r, f_n, arm, wi));
      }
    } else {
      V3 tj = cross(force, lever_j);  // lever_j x (-F)
      if (rolling_mode != 0) {
        const V mu_r = param(b.mu_r, u_mu_r, c);
        if (rolling_mode == static_cast<int>(BatchRolling::kLiggghts)) {
          const V3 roll = rolling(d, mu_r, f_n, r_star, sub(wi, wj));
          ti = add(ti, roll);
          tj = sub(tj, roll);
        } else {
          ti = add(ti, rolling(d, mu_r, f_n, hn::Sqrt(dot(lever_i, lever_i)), wi));
          tj = add(tj, rolling(d, mu_r, f_n, hn::Sqrt(dot(lever_j, lever_j)), wj));
        }
      }
      store3(d, tj, b.tjx, b.tjy, b.tjz, c);
    }
    store3(d, spring, b.sx, b.sy, b.sz, c);
    store3(d, force, b.fx, b.fy, b.fz, c);
    store3(d, ti, b.tix, b.tiy, b.tiz, c);
  }
}

void HertzMindlinBatch(ContactBatch& b, double dt, int rolling_mode) {
  Batch<false>(b, dt, rolling_mode);
}

void HertzMindlinWallBatch(ContactBatch& b, double dt, int rolling_mode) {
  Batch<true>(b, dt, rolling_mode);
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dem {

HWY_EXPORT(HertzMindlinBatch);
HWY_EXPORT(HertzMindlinWallBatch);
HWY_EXPORT(TargetName);

void hertz_mindlin_batch(ContactBatch& b, double dt, BatchRolling rolling) {
  HWY_DYNAMIC_DISPATCH(HertzMindlinBatch)(b, dt, static_cast<int>(rolling));
}

void hertz_mindlin_wall_batch(ContactBatch& b, double dt, BatchRolling rolling) {
  HWY_DYNAMIC_DISPATCH(HertzMindlinWallBatch)(b, dt, static_cast<int>(rolling));
}

void pad_batch(ContactBatch& b) {
  if (b.n == 0) return;
  const int last = b.n - 1;
  double* arrays[] = {b.dx,     b.dy,   b.dz,   b.dist2, b.overlap, b.ri,  b.rj,  b.m_star,
                      b.oix,    b.oiy,  b.oiz,  b.ojx,   b.ojy,     b.ojz, b.dvx, b.dvy,
                      b.dvz,    b.wix,  b.wiy,  b.wiz,   b.wjx,     b.wjy, b.wjz, b.e_star,
                      b.g_star, b.beta, b.mu_s, b.mu_r,  b.ratio,   b.sx,  b.sy,  b.sz};
  for (int c = b.n; c < b.n + kBatchPadding && c < ContactBatch::kSize; ++c)
    for (double* a : arrays) a[c] = a[last];
}

const char* batch_kernel_target() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace dem
#endif

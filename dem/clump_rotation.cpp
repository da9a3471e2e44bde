// One step of a clump's rotation (dem/clump_rotation.hpp): the scalar reference, and the
// batch compiled once per instruction set (foreach_target.h) with HWY_DYNAMIC_DISPATCH.
#include "dem/clump_rotation.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/clump_rotation.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "dem/simd_vec3-inl.h"

HWY_BEFORE_NAMESPACE();
namespace dem {
namespace HWY_NAMESPACE {

struct VQ {
  V w, x, y, z;
};

/// rotate(q, v) = v + w t + u x t with t = 2 u x v (vec3.hpp); inverse: by q* instead.
HWY_INLINE V3 rotate(const VQ& q, const V3& v, bool inverse) {
  const V3 u = inverse ? V3{hn::Neg(q.x), hn::Neg(q.y), hn::Neg(q.z)} : V3{q.x, q.y, q.z};
  V3 t = cross(u, v);
  t = {hn::Add(t.x, t.x), hn::Add(t.y, t.y), hn::Add(t.z, t.z)};
  const V3 c = cross(u, t);
  return {hn::Add(hn::MulAdd(q.w, t.x, v.x), c.x), hn::Add(hn::MulAdd(q.w, t.y, v.y), c.y),
          hn::Add(hn::MulAdd(q.w, t.z, v.z), c.z)};
}
/// w(q) = R(q) I^-1 R(q)^T L.
HWY_INLINE V3 omega_at(const VQ& q, const V3& inv_i, const V3& L) {
  const V3 lb = rotate(q, L, true);
  return rotate(q, {hn::Mul(inv_i.x, lb.x), hn::Mul(inv_i.y, lb.y), hn::Mul(inv_i.z, lb.z)}, false);
}
/// quat(s w) q0 by the Taylor series of quat_from_rotation_vector(); `large` collects the
/// lanes whose turn reaches the series' limit.
HWY_INLINE VQ turn(D d, V s, const V3& w, const VQ& q0, hn::Mask<D>& large) {
  const V3 th{hn::Mul(s, w.x), hn::Mul(s, w.y), hn::Mul(s, w.z)};
  const V a2 = hn::MulAdd(th.x, th.x, hn::MulAdd(th.y, th.y, hn::Mul(th.z, th.z)));
  large = hn::Or(large, hn::Not(hn::Lt(a2, hn::Set(d, kSmallRotationAngle2))));
  const V c = hn::NegMulAdd(a2, hn::NegMulAdd(a2, hn::Set(d, 1.0 / 384), hn::Set(d, 1.0 / 8)),
                            hn::Set(d, 1.0));
  const V k = hn::NegMulAdd(a2, hn::NegMulAdd(a2, hn::Set(d, 1.0 / 3840), hn::Set(d, 1.0 / 48)),
                            hn::Set(d, 0.5));
  const V px = hn::Mul(th.x, k), py = hn::Mul(th.y, k), pz = hn::Mul(th.z, k);
  // (c, p) * (q0.w, u): w = c w0 - p.u; v = c u + w0 p + p x u
  const V3 p{px, py, pz}, u{q0.x, q0.y, q0.z};
  const V3 pu = cross(p, u);
  const V pdu = hn::MulAdd(px, q0.x, hn::MulAdd(py, q0.y, hn::Mul(pz, q0.z)));
  return {hn::MulSub(c, q0.w, pdu), hn::Add(hn::MulAdd(c, q0.x, hn::Mul(q0.w, px)), pu.x),
          hn::Add(hn::MulAdd(c, q0.y, hn::Mul(q0.w, py)), pu.y),
          hn::Add(hn::MulAdd(c, q0.z, hn::Mul(q0.w, pz)), pu.z)};
}

void RotateClumpBatch(RotationBatch& b, double dt) {
  const D d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  // Padding lanes: a body at rest with unit inertia, so they compute finite numbers.
  for (int i = b.n; i < b.n + lanes && i < RotationBatch::kSize; ++i) {
    b.lx[i] = b.ly[i] = b.lz[i] = 0;
    b.ix[i] = b.iy[i] = b.iz[i] = 1;
    b.qw[i] = 1;
    b.qx[i] = b.qy[i] = b.qz[i] = 0;
  }
  const V h = hn::Set(d, 0.5 * dt), vdt = hn::Set(d, dt), one = hn::Set(d, 1.0);
  for (int c = 0; c < b.n; c += lanes) {
    const V3 L{hn::Load(d, b.lx + c), hn::Load(d, b.ly + c), hn::Load(d, b.lz + c)};
    const V3 ii{hn::Load(d, b.ix + c), hn::Load(d, b.iy + c), hn::Load(d, b.iz + c)};
    const VQ q0{hn::Load(d, b.qw + c), hn::Load(d, b.qx + c), hn::Load(d, b.qy + c),
                hn::Load(d, b.qz + c)};
    auto large = hn::FirstN(d, 0);
    V3 w = omega_at(q0, ii, L);
    for (int it = 0; it < 2; ++it) w = omega_at(turn(d, h, w, q0, large), ii, L);
    VQ q1 = turn(d, vdt, w, q0, large);
    const V n2 =
        hn::MulAdd(q1.w, q1.w, hn::MulAdd(q1.x, q1.x, hn::MulAdd(q1.y, q1.y, hn::Mul(q1.z, q1.z))));
    const V s = hn::Div(one, hn::Sqrt(n2));
    q1 = {hn::Mul(q1.w, s), hn::Mul(q1.x, s), hn::Mul(q1.y, s), hn::Mul(q1.z, s)};
    w = omega_at(q1, ii, L);
    hn::Store(q1.w, d, b.qw + c);
    hn::Store(q1.x, d, b.qx + c);
    hn::Store(q1.y, d, b.qy + c);
    hn::Store(q1.z, d, b.qz + c);
    hn::Store(w.x, d, b.wx + c);
    hn::Store(w.y, d, b.wy + c);
    hn::Store(w.z, d, b.wz + c);
    hn::Store(hn::IfThenElseZero(large, one), d, b.large + c);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace dem
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dem {

ClumpRotation rotate_clump(const Vec3& L, const Vec3& inv_i, const Quat& q0, double dt) {
  const double h = 0.5 * dt;
  auto omega_at = [&](const Quat& q) { return rotate(q, hadamard(inv_i, rotate_inverse(q, L))); };
  // The midpoint poses are products of unit quaternions, unit to round-off: only the step's
  // pose is normalised.
  Vec3 w_mid = omega_at(q0);
  for (int it = 0; it < 2; ++it) w_mid = omega_at(quat_from_rotation_vector(h * w_mid) * q0);
  ClumpRotation out;
  out.q = normalized(quat_from_rotation_vector(dt * w_mid) * q0);
  const RotationMatrix r(out.q);
  out.omega = r * hadamard(inv_i, r.transpose_times(L));
  return out;
}

HWY_EXPORT(RotateClumpBatch);

void rotate_clump_batch(RotationBatch& b, double dt) {
  HWY_DYNAMIC_DISPATCH(RotateClumpBatch)(b, dt);
}

}  // namespace dem
#endif

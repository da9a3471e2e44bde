// 3-vectors of SIMD lanes (one contact or body a lane) for the Highway kernels
// (contact_batch.cpp, clump_rotation.cpp). A per-target header: included after
// <hwy/highway.h> by a file compiled once per instruction set (foreach_target.h), so it has
// Highway's toggle guard instead of #pragma once.
#if defined(DEM_SIMD_VEC3_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef DEM_SIMD_VEC3_INL_H_
#undef DEM_SIMD_VEC3_INL_H_
#else
#define DEM_SIMD_VEC3_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace dem {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

struct V3 {
  V x, y, z;
};

HWY_INLINE V3 load3(D d, const double* x, const double* y, const double* z, int c) {
  return {hn::LoadU(d, x + c), hn::LoadU(d, y + c), hn::LoadU(d, z + c)};
}
HWY_INLINE void store3(D d, const V3& v, double* x, double* y, double* z, int c) {
  hn::StoreU(v.x, d, x + c);
  hn::StoreU(v.y, d, y + c);
  hn::StoreU(v.z, d, z + c);
}
HWY_INLINE V dot(const V3& a, const V3& b) {
  return hn::MulAdd(a.x, b.x, hn::MulAdd(a.y, b.y, hn::Mul(a.z, b.z)));
}
HWY_INLINE V3 scale(V s, const V3& a) {
  return {hn::Mul(s, a.x), hn::Mul(s, a.y), hn::Mul(s, a.z)};
}
HWY_INLINE V3 add(const V3& a, const V3& b) {
  return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)};
}
HWY_INLINE V3 sub(const V3& a, const V3& b) {
  return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)};
}
/// a + s b
HWY_INLINE V3 add_scaled(const V3& a, V s, const V3& b) {
  return {hn::MulAdd(s, b.x, a.x), hn::MulAdd(s, b.y, a.y), hn::MulAdd(s, b.z, a.z)};
}
HWY_INLINE V3 cross(const V3& a, const V3& b) {
  return {hn::MulSub(a.y, b.z, hn::Mul(a.z, b.y)), hn::MulSub(a.z, b.x, hn::Mul(a.x, b.z)),
          hn::MulSub(a.x, b.y, hn::Mul(a.y, b.x))};
}
HWY_INLINE V3 select(hn::Mask<D> m, const V3& a, const V3& b) {
  return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}

}  // namespace HWY_NAMESPACE
}  // namespace dem
HWY_AFTER_NAMESPACE();

#endif  // DEM_SIMD_VEC3_INL_H_

#pragma once
/// \file Small fixed-size vector and quaternion types for the DEM hot loops.
/// Plain aggregates of doubles so that arrays of them stay contiguous and trivially copyable.

#include <cmath>

namespace dem {

/// 3-vector of doubles; units are those of the quantity it holds.
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  constexpr Vec3& operator+=(const Vec3& b) {
    x += b.x;
    y += b.y;
    z += b.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& b) {
    x -= b.x;
    y -= b.y;
    z -= b.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr double operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }
};

constexpr Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
constexpr Vec3 operator*(const Vec3& a, double s) { return {s * a.x, s * a.y, s * a.z}; }
constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double norm2(const Vec3& a) { return dot(a, a); }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
/// Component-wise product (used for diagonal inertia tensors).
constexpr Vec3 hadamard(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline bool is_finite(const Vec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

/// Unit quaternion w + xi + yj + zk for body orientation (body frame -> world frame).
struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

constexpr Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
constexpr Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
inline Quat normalized(const Quat& q) {
  const double s = 1.0 / std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}
/// Rotates v from the body frame to the world frame: q v q*.
constexpr Vec3 rotate(const Quat& q, const Vec3& v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}
/// Rotates v from the world frame to the body frame: q* v q.
constexpr Vec3 rotate_inverse(const Quat& q, const Vec3& v) { return rotate(conjugate(q), v); }
/// Quaternion of a rotation by |theta| [rad] about theta / |theta|. Below
/// kSmallRotationAngle2 (a DEM step turns a body by ~1e-5 rad) cos(a/2) and sin(a/2) / a come
/// from their Taylor series to a^4: the first term left out, a^6 / 46080, is below a quarter
/// of an ulp of 1 there, and no sqrt, sin, cos or division is needed. Above, from sin and cos.
inline constexpr double kSmallRotationAngle2 = 1e-4;  ///< [rad^2]: |theta| < 0.01 rad
inline Quat quat_from_rotation_vector(const Vec3& theta) {
  const double a2 = norm2(theta);
  if (a2 < kSmallRotationAngle2) {
    const double c = 1.0 - a2 * (1.0 / 8 - a2 * (1.0 / 384));
    const double s = 0.5 - a2 * (1.0 / 48 - a2 * (1.0 / 3840));
    return {c, theta.x * s, theta.y * s, theta.z * s};
  }
  const double angle = std::sqrt(a2);
  const double s = std::sin(0.5 * angle) / angle;
  return {std::cos(0.5 * angle), theta.x * s, theta.y * s, theta.z * s};
}

/// Rotation matrix of a unit quaternion, by rows: R v = rotate(q, v). Cheaper than rotate()
/// when one pose turns several vectors (a clump's spheres).
struct RotationMatrix {
  Vec3 r0, r1, r2;
  explicit constexpr RotationMatrix(const Quat& q)
      : r0{1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y - q.w * q.z),
           2 * (q.x * q.z + q.w * q.y)},
        r1{2 * (q.x * q.y + q.w * q.z), 1 - 2 * (q.x * q.x + q.z * q.z),
           2 * (q.y * q.z - q.w * q.x)},
        r2{2 * (q.x * q.z - q.w * q.y), 2 * (q.y * q.z + q.w * q.x),
           1 - 2 * (q.x * q.x + q.y * q.y)} {}
  /// R v: body frame -> world.
  constexpr Vec3 operator*(const Vec3& v) const { return {dot(r0, v), dot(r1, v), dot(r2, v)}; }
  /// R^T v: world -> body frame.
  constexpr Vec3 transpose_times(const Vec3& v) const { return v.x * r0 + v.y * r1 + v.z * r2; }
};

}  // namespace dem

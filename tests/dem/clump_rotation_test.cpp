// The batch rotation of clumps against the scalar reference, body by body, and against the
// torque-free precession of a symmetric top; the small-angle series of
// quat_from_rotation_vector() against sin and cos; the rotation matrix against rotate().
#include "dem/clump_rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dem {
namespace {

Quat random_unit_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalized({g(rng), g(rng), g(rng), g(rng)});
}

double ulps_apart(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b) * 0x1p-52, 0x1p-1074);
}

TEST(ClumpRotation, SmallAngleSeriesIsSinAndCosToAnUlp) {
  for (double a : {0.0, 1e-12, 1e-8, 1e-5, 1e-3, 5e-3, 9.99e-3}) {
    const Vec3 axis{0.48, -0.6, 0.64};  // unit
    const Quat q = quat_from_rotation_vector(a * axis);
    EXPECT_LE(ulps_apart(q.w, std::cos(0.5 * a)), 1.0) << a;
    if (a > 0) {
      EXPECT_LE(ulps_apart(q.x, 0.48 * std::sin(0.5 * a)), 2.0) << a;
    }
  }
  // Across the series' limit the quaternion is continuous.
  const double lim = std::sqrt(kSmallRotationAngle2);
  const Quat below = quat_from_rotation_vector({lim * (1 - 1e-15), 0, 0});
  const Quat above = quat_from_rotation_vector({lim * (1 + 1e-15), 0, 0});
  EXPECT_NEAR(below.w, above.w, 1e-15);
  EXPECT_NEAR(below.x, above.x, 1e-15);
}

TEST(ClumpRotation, RotationMatrixTurnsAsTheQuaternion) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Quat q = random_unit_quat(rng);
    const Vec3 v{0.3, -1.2, 2.5};
    const RotationMatrix r(q);
    const Vec3 a = r * v, b = rotate(q, v), c = r.transpose_times(v), d = rotate_inverse(q, v);
    EXPECT_NEAR(norm(a - b), 0.0, 1e-14);
    EXPECT_NEAR(norm(c - d), 0.0, 1e-14);
  }
}

// Random clumps (moments 1e-9..1e-6 kg m^2, turns of 1e-7..1e-3 rad a step): the batch gives
// the scalar reference's pose and angular velocity within a few ulps (fused multiply-adds),
// lane by lane, whatever the batch size.
TEST(ClumpRotation, BatchMatchesTheScalarReference) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const double dt = 1e-6;
  for (int n : {1, 3, 8, 37, kRotationBatchCapacity}) {
    RotationBatch b;
    std::vector<ClumpRotation> ref;
    for (int i = 0; i < n; ++i) {
      const Vec3 inertia{std::pow(10, -9 + 3 * u(rng)), std::pow(10, -9 + 3 * u(rng)),
                         std::pow(10, -9 + 3 * u(rng))};
      const Vec3 inv{1 / inertia.x, 1 / inertia.y, 1 / inertia.z};
      const Quat q0 = random_unit_quat(rng);
      // omega of 0.1..1000 rad/s about a random direction, as world L = R I R^T omega.
      const Vec3 dir = rotate(random_unit_quat(rng), {1, 0, 0});
      const Vec3 w = std::pow(10, -1 + 4 * u(rng)) * dir;
      const Vec3 L = rotate(q0, hadamard(inertia, rotate_inverse(q0, w)));
      b.push(i, L, inv, q0);
      ref.push_back(rotate_clump(L, inv, q0, dt));
    }
    rotate_clump_batch(b, dt);
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(b.large[i], 0.0) << i;
      const ClumpRotation& r = ref[static_cast<std::size_t>(i)];
      const Quat q{b.qw[i], b.qx[i], b.qy[i], b.qz[i]};
      for (double e : {q.w - r.q.w, q.x - r.q.x, q.y - r.q.y, q.z - r.q.z})
        EXPECT_LE(std::abs(e), 1e-15) << "lane " << i << " of " << n;
      const Vec3 w{b.wx[i], b.wy[i], b.wz[i]};
      EXPECT_LE(norm(w - r.omega), 1e-12 * norm(r.omega)) << "lane " << i << " of " << n;
    }
  }
}

TEST(ClumpRotation, ATurnPastTheSeriesIsFlaggedForTheScalarPath) {
  RotationBatch b;
  const Vec3 inv{1e6, 1e6, 1e6};
  b.push(0, {0, 0, 1e-6}, inv, {});  // 1 rad/s: 1e-6 rad a step
  b.push(1, {0, 0, 2e-2}, inv, {});  // 2e4 rad/s: 0.02 rad a step
  b.push(2, {0, 1e-6, 0}, inv, {});
  rotate_clump_batch(b, 1e-6);
  EXPECT_EQ(b.large[0], 0.0);
  EXPECT_EQ(b.large[1], 1.0);
  EXPECT_EQ(b.large[2], 0.0);
}

// Torque-free symmetric top (I1 = I2 = 2, I3 = 1 x 1e-8 kg m^2): in the body frame omega
// turns about the symmetry axis at Omega = (I3 - I1) / I1 omega_3 (Landau & Lifshitz, sec.
// 33) with |omega_perp| and omega_3 constant. 20,000 batch steps of 1 us.
TEST(ClumpRotation, BatchStepsFollowTheSymmetricTopsPrecession) {
  const double i1 = 2e-8, i3 = 1e-8, dt = 1e-6;
  const Vec3 inertia{i1, i1, i3}, inv{1 / i1, 1 / i1, 1 / i3};
  const Vec3 w0{30.0, 0.0, 50.0};  // body frame at t = 0 [rad/s]
  Quat q{};
  const Vec3 L = rotate(q, hadamard(inertia, w0));  // world, constant
  const int steps = 20000;
  Vec3 w_world{};
  for (int s = 0; s < steps; ++s) {
    RotationBatch b;
    b.push(0, L, inv, q);
    rotate_clump_batch(b, dt);
    ASSERT_EQ(b.large[0], 0.0);
    q = {b.qw[0], b.qx[0], b.qy[0], b.qz[0]};
    w_world = {b.wx[0], b.wy[0], b.wz[0]};
  }
  const Vec3 wb = rotate_inverse(q, w_world);
  const double t = steps * dt, omega_p = (i3 - i1) / i1 * w0.z;
  const Vec3 expect{30.0 * std::cos(omega_p * t), 30.0 * std::sin(omega_p * t), 50.0};
  EXPECT_NEAR(wb.x, expect.x, 1e-3);
  EXPECT_NEAR(wb.y, expect.y, 1e-3);
  EXPECT_NEAR(wb.z, expect.z, 1e-9);
  // |L| exactly; the world L it implies is the one we started with.
  const Vec3 l_now = rotate(q, hadamard(inertia, wb));
  EXPECT_LE(norm(l_now - L), 1e-12 * norm(L));
}

}  // namespace
}  // namespace dem

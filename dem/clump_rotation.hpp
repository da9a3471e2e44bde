#pragma once
/// \file One step of a clump's rotation (dem/integrate.hpp): the implicit midpoint rule on the
/// world angular momentum, as a scalar reference and as a batch vectorised with Google
/// Highway (run-time dispatch, as contact_batch.hpp).
///
/// Given the world angular momentum L (already kicked), the inverse principal moments and
/// the pose q0, the step's pose is q1 = quat(dt w_mid) q0, where quat(theta) is the rotation
/// by the rotation vector theta and w(q) = R(q) I^-1 R(q)^T L; the midpoint's w_mid comes
/// from two fixed-point passes w_mid <- w(quat(dt/2 w_mid) q0) from w(q0). The returned
/// angular velocity is w(q1). The rule keeps |L| exactly and the kinetic energy of a free
/// body to O(dt^2) without drift.
///
/// The batch evaluates the three small rotations from the Taylor series of
/// quat_from_rotation_vector() only; a lane whose turn reaches sqrt(kSmallRotationAngle2)
/// (0.01 rad in a step: far beyond what the DEM time step allows) is flagged `large` and the
/// caller redoes it with rotate_clump(). Each lane is one body and no lane reads another's, so
/// a body's result does not depend on the batch it is in (nor on the thread count). With
/// fused multiply-adds (AVX2 and later) the batch differs from the scalar reference in the
/// last bits; tests/dem/clump_rotation_test.cpp bounds the difference.

#include <cstdint>

#include "dem/vec3.hpp"

namespace dem {

/// Pose and angular velocity after a step.
struct ClumpRotation {
  Quat q;      ///< principal frame -> world, normalised
  Vec3 omega;  ///< world [rad/s]
};

/// The scalar reference: one step dt [s] of a clump with world angular momentum L
/// [kg m^2/s], inverse principal moments inv_i [1/(kg m^2)] and pose q0.
ClumpRotation rotate_clump(const Vec3& L, const Vec3& inv_i, const Quat& q0, double dt);

/// Bodies per rotation batch, and padding lanes so the widest vector never reads past.
inline constexpr int kRotationBatchCapacity = 256;
inline constexpr int kRotationBatchPadding = 8;

/// Inputs and outputs of one batch, structure of arrays.
struct RotationBatch {
  static constexpr int kSize = kRotationBatchCapacity + kRotationBatchPadding;
  int n = 0;                                           ///< bodies in the batch
  int32_t body[kSize];                                 ///< the caller's body index of each lane
  alignas(64) double lx[kSize], ly[kSize], lz[kSize];  ///< L, world [kg m^2/s]
  alignas(64) double ix[kSize], iy[kSize], iz[kSize];  ///< inverse principal moments
  alignas(64) double qw[kSize], qx[kSize], qy[kSize], qz[kSize];  ///< in: q0; out: q1
  alignas(64) double wx[kSize], wy[kSize], wz[kSize];             ///< out: omega, world [rad/s]
  alignas(64) double large[kSize];  ///< out: 1 where a turn was too large for the series
  /// Appends a body (its lane's outputs are set by rotate_clump_batch()).
  void push(int32_t b, const Vec3& L, const Vec3& inv_i, const Quat& q0) {
    body[n] = b;
    lx[n] = L.x, ly[n] = L.y, lz[n] = L.z;
    ix[n] = inv_i.x, iy[n] = inv_i.y, iz[n] = inv_i.z;
    qw[n] = q0.w, qx[n] = q0.x, qy[n] = q0.y, qz[n] = q0.z;
    ++n;
  }
};

/// One step dt [s] of every body of the batch; the padding lanes are filled by the call.
void rotate_clump_batch(RotationBatch& b, double dt);

}  // namespace dem

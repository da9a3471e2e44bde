#pragma once
/// \file Hertz-Mindlin over a batch of touching contacts, vectorised with Google Highway and
/// dispatched at run time (SSE4, AVX2, AVX-512 or the portable fallback, whichever the CPU
/// runs best; no -march needed). The scalar law of contact_hertz_mindlin.hpp stays the
/// reference: tests/dem/contact_batch_test.cpp holds this kernel to it on random contacts.
///
/// The pair kernel (contact_forces.cpp) fills a ContactBatch of up to kBatchCapacity touching
/// contacts in list order, runs hertz_mindlin_batch() on it and writes the results back. Each
/// lane is one contact and no lane reads another's, so a contact's result does not depend on
/// where a batch starts: results stay independent of the thread count. They are not bitwise
/// those of the scalar kernel: the batch forms the contact point and levers in one general
/// way for spheres and clumps alike, and uses fused multiply-adds where the CPU has them
/// (AVX2 and later), so they differ in the last bits from the scalar law (and from one
/// instruction set to another).

#include <cstddef>
#include <cstdint>

namespace dem {

/// Contacts per batch. 256 contacts of inputs and outputs (~80 kB) stay in a core's L2.
inline constexpr int kBatchCapacity = 256;
/// Extra lanes past the last contact, so the widest vector (8 doubles) never reads beyond.
inline constexpr int kBatchPadding = 8;

/// Inputs and outputs of one batch, structure of arrays, kBatchCapacity + kBatchPadding long.
struct ContactBatch {
  static constexpr int kSize = kBatchCapacity + kBatchPadding;
  int n = 0;  ///< contacts in the batch
  /// Hints of the filler, so that it need not write what every lane shares: every lane's
  /// oi and oj are zero (plain spheres: the arrays are not read) ...
  bool offsets_zero = false;
  /// ... every lane has the pair parameters `uniform` (the six arrays are not read).
  bool params_uniform = false;
  struct Params {
    double e_star, g_star, beta, mu_s, mu_r, ratio;
  } uniform{};
  int32_t pair[kSize];  ///< the contact's pair index in the neighbour list (for the write-back)
  int32_t row[kSize];   ///< its sphere i
  // --- inputs (the pair kernel gathers them) --------------------------------------------
  /// x_i - x_j [m]; a wall batch: the unit normal from the wall to sphere i [-]
  alignas(64) double dx[kSize], dy[kSize], dz[kSize];
  alignas(64) double dist2[kSize];          ///< |x_i - x_j|^2 [m^2] (not read by a wall batch)
  alignas(64) double overlap[kSize];        ///< a wall batch only: the overlap [m], > 0
  alignas(64) double ri[kSize], rj[kSize];  ///< sphere radii [m]
  alignas(64) double m_star[kSize];         ///< effective mass [kg]
  /// Sphere centre minus its body's centre of mass, for i and j [m] (zero for spheres).
  alignas(64) double oix[kSize], oiy[kSize], oiz[kSize], ojx[kSize], ojy[kSize], ojz[kSize];
  alignas(64) double dvx[kSize], dvy[kSize], dvz[kSize];  ///< v_i - v_j of the bodies [m/s]
  alignas(64) double wix[kSize], wiy[kSize], wiz[kSize];  ///< omega of i's body [rad/s]
  alignas(64) double wjx[kSize], wjy[kSize], wjz[kSize];  ///< omega of j's body [rad/s]
  /// Pair parameters (PairParams) of each contact.
  alignas(64) double e_star[kSize], g_star[kSize], beta[kSize], mu_s[kSize], mu_r[kSize],
      ratio[kSize];
  // --- in and out: the tangential spring [m] ---------------------------------------------
  alignas(64) double sx[kSize], sy[kSize], sz[kSize];
  // --- outputs ----------------------------------------------------------------------------
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];     ///< force on i [N]
  alignas(64) double tix[kSize], tiy[kSize], tiz[kSize];  ///< torque on i's body [N m]
  alignas(64) double tjx[kSize], tjy[kSize], tjz[kSize];  ///< torque on j's body [N m]
};

/// How rolling friction enters the batch (RollingModel of contact_model.hpp).
enum class BatchRolling : int {
  kNone = 0,      ///< no pair has rolling friction
  kLiggghts = 1,  ///< tau = -mu_r F_n R* w_rel/|w_rel| on i, the opposite on j
  kEdem = 2,      ///< tau_i = -mu_r F_n |lever_i| w_i/|w_i|, the same form for j
};

/// Evaluates the batch: for each contact c < b.n the normal, the Hertz-Mindlin force (EDEM
/// damping, Coulomb cap, spring rotated into the tangent plane and advanced by v_t dt) and
/// the torques, exactly the law of hertz_mindlin() and the levers of the pair kernel. Lanes
/// from b.n up to the vector width are padding and must hold finite inputs (copies).
void hertz_mindlin_batch(ContactBatch& b, double dt, BatchRolling rolling);

/// The same law for sphere-wall contacts, as the wall kernel forms them (a partner of
/// infinite radius and mass M): the normal (dx, dy, dz) and `overlap` are given, R* = r_i,
/// the lever runs from i's body centre to the middle of the overlap, v_rel = dv + w_i x lever
/// (dv = v_i - v_wall), and rolling friction acts with w_i alone (LIGGGHTS form: R* = r_i;
/// EDEM form: |lever|). rj, oj, wj and the j torques are neither read nor written.
void hertz_mindlin_wall_batch(ContactBatch& b, double dt, BatchRolling rolling);

/// Fills the padding lanes [b.n, b.n + kBatchPadding) with copies of the last contact.
void pad_batch(ContactBatch& b);

/// The instruction set the run-time dispatch chose, e.g. "AVX2" (for the benchmark).
const char* batch_kernel_target();

}  // namespace dem

#pragma once
/// \file Contact forces of a step: the pair kernel over the neighbour list, the wall kernel,
/// and the gather that sums every body's forces in a fixed order.
///
/// Pair kernel: rows of the half list in parallel, last to first; each row's i side is summed in
/// registers into a per-sphere total, its j side written to a slot of a per-body range (CSR by j's
/// body, pairs in ascending order), so no two threads write one value and no atomics are
/// needed. Gather: per body, gravity, then its spheres' row totals, then its j-side slots,
/// then its wall contacts, always in that order; wall totals are summed per block of bodies
/// and then over blocks in order. Results therefore do not depend on the thread count.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "dem/body_arrays.hpp"
#include "dem/contact_batch.hpp"
#include "dem/contact_model.hpp"
#include "dem/material.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/sphere_arrays.hpp"
#include "dem/vec3.hpp"
#include "dem/walls.hpp"

namespace dem {

/// One contact, for output and analysis.
struct ContactRecord {
  int body_i = -1;              ///< body id of i
  int body_j = -1;              ///< body id of j, or -1 for a wall
  int wall = -1;                ///< wall index, or -1 for a particle pair
  int sphere_i = -1;            ///< sphere index of i
  int sphere_j = -1;            ///< sphere index of j (-1 for a wall)
  Vec3 point;                   ///< contact point [m]
  Vec3 normal;                  ///< unit normal from j (or the wall) to i
  double overlap = 0;           ///< [m]
  Vec3 force;                   ///< total force on i [N]
  double normal_force = 0;      ///< F . n [N]
  double tangential_force = 0;  ///< |F - (F . n) n| [N]
};

/// The contact of largest k_n / m* (smallest critical time step), for the time-step check.
struct StiffestContact {
  bool found = false;
  double normal_stiffness = 0.0;     ///< k_n = dF_n/d delta [N/m] (Hertz: 2 E* sqrt(R* delta))
  double effective_mass = 0.0;       ///< m* [kg]
  double overlap = 0.0;              ///< [m]
  int sphere_i = -1, sphere_j = -1;  ///< sphere_j = -1 for a wall contact
  int wall = -1;
  /// Critical step of central differences for the linearised undamped contact,
  /// 2 sqrt(m* / k_n) [s].
  double critical_dt() const;
};

/// What the kernels read besides the state: fixed for a run.
/// Which pair kernel evaluates the sphere-sphere contacts.
enum class PairKernel {
  kScalar,  ///< one contact at a time, the reference (contact_hertz_mindlin.hpp)
  kBatch,   ///< touching contacts gathered in batches, SIMD with run-time dispatch
            ///< (contact_batch.hpp): equal to the scalar one to rounding, not bitwise
};

struct ContactSetup {
  ContactLaw law = ContactLaw::kHertzMindlin;
  RollingModel rolling = RollingModel::kEdemCdt;
  double dt = 0.0;  ///< time step [s] (tangential spring increment)
  Vec3 gravity;     ///< [m/s^2], added first in every body's sum
  PairKernel pair_kernel = PairKernel::kScalar;
};

class ContactForces {
 public:
  /// Sizes the per-wall sums once for a run of n_bodies bodies and n_walls walls.
  void configure(const ContactSetup& setup, int n_bodies, int n_walls);
  /// Lays out the j-side slots and per-contact outputs for the current lists. Call after
  /// every neighbour-list build (the only place this room allocates).
  void layout(const NeighbourList& nl, const SphereArrays& spheres, int n_bodies);

  /// Pair kernel: forces of every listed pair that overlaps; updates the pairs' springs and
  /// contact flags. Reads the body velocities and the sphere positions.
  void pair_forces(NeighbourList& nl, const SphereArrays& spheres, const BodyArrays& bodies,
                   const MaterialTable& materials);
  /// Gather: per body, gravity + pair forces + wall forces (wall kernel) into
  /// bodies.force/torque; updates the wall springs and the per-wall totals.
  void gather(NeighbourList& nl, const SphereArrays& spheres, BodyArrays& bodies,
              const std::vector<Wall>& walls, const MaterialTable& materials);

  /// Net force exerted BY the particles ON each wall in the last gather [N].
  const std::vector<Vec3>& wall_force() const { return wall_force_; }
  /// Every touching sphere-sphere and sphere-wall contact with its last force.
  std::vector<ContactRecord> records(const NeighbourList& nl, const SphereArrays& spheres,
                                     const std::vector<Wall>& walls) const;
  /// Elastic energy stored in all touching contacts [J] (pairs first, then walls).
  double elastic_energy(const NeighbourList& nl, const SphereArrays& spheres,
                        const std::vector<Wall>& walls, const MaterialTable& materials) const;
  /// The touching contact with the largest k_n / m*, pairs and walls (found = false if none).
  StiffestContact stiffest_contact(const NeighbourList& nl, const SphereArrays& spheres,
                                   const BodyArrays& bodies, const std::vector<Wall>& walls,
                                   const MaterialTable& materials) const;
  /// How the normal load on wall w responds to its motion now: the sums over its contacts
  /// of the normal stiffness [N/m] and of the normal damping coefficient [N s/m].
  struct WallResponse {
    double stiffness = 0.0, damping = 0.0;
  };
  WallResponse wall_response(int w, const NeighbourList& nl, const SphereArrays& spheres,
                             const BodyArrays& bodies, const std::vector<Wall>& walls,
                             const MaterialTable& materials) const;
  /// Bytes of the per-sphere and per-pair arrays (the per-block wall sums not included).
  std::size_t memory_bytes() const;

 private:
  void ensure_batches();  // the batch kernels' per-thread batches
  ContactSetup setup_;
  // Per sphere: force and torque of the pairs of its own row (the i side).
  std::vector<Vec3> row_force_, row_torque_;
  // The j side of every pair, in body order (CSR by body_ref_start_): pair k writes its
  // force on j and torque on j's body to slot pair_slot_[k]. Zero for pairs not in contact.
  std::vector<int32_t> pair_slot_, body_ref_start_;
  std::vector<Vec3> jside_force_, jside_torque_;
  // Per wall candidate: the last force on the sphere [N].
  std::vector<Vec3> wall_contact_force_;
  // Per block of bodies and wall: partial wall sums; then the totals.
  std::vector<Vec3> block_wall_, wall_force_;
  int n_blocks_ = 0;
  // The batch kernel's per-thread batches (~90 kB each), made before the first step, and the
  // layout's fill counters. Scratch space: a copy of the system starts without them and
  // makes its own.
  struct Scratch {
    std::vector<std::unique_ptr<ContactBatch>> batches;
    std::vector<int32_t> fill;
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) { return *this; }
    Scratch(Scratch&&) = default;
    Scratch& operator=(Scratch&&) = default;
  };
  Scratch scratch_;
};

}  // namespace dem

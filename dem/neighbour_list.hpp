#pragma once
/// \file Verlet neighbour list with a skin: the sphere-pair table, the sphere-wall candidates,
/// the contact history keyed by them (tangential springs), its carry-over across rebuilds and
/// the rebuild rule.
///
/// Pair table: a half list in CSR form by the first sphere, i < j, spheres of different
/// bodies within r_i + r_j + skin at the build, each row sorted by j. Wall candidates: CSR by
/// sphere, wall index ascending, every wall the sphere may reach before the next build. Both
/// orders are fixed by the sphere and wall indices alone, so any list that holds all
/// touching pairs gives the same sums (the kernels skip the others).
///
/// Two levels (a Verlet list of a Verlet list): the cell-list build keeps every pair within
/// r_i + r_j + skin (the outer list), and the pair table the kernels walk holds only those
/// within r_i + r_j + inner_skin (inner_skin <= skin), refreshed from the outer list whenever
/// a sphere has moved more than inner_skin/2 since the last refresh. In a slow bed most
/// outer pairs are near misses; the kernels then walk and gather about half as many entries.
/// The outer list stays valid while every sphere is within skin/2 of its place at the outer
/// build (rebuild_kind()); inner_skin = skin is the one-level list.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/cell_list.hpp"
#include "dem/sphere_arrays.hpp"
#include "dem/vec3.hpp"
#include "dem/walls.hpp"

namespace dem {

/// Saved contact history, keyed by sphere pair and by (sphere, wall); both sorted by key.
struct ContactHistory {
  std::vector<int32_t> pair_i, pair_j;
  std::vector<Vec3> pair_spring;  ///< tangential spring of pair (i, j) [m]
  std::vector<int32_t> wall_sphere, wall_index;
  std::vector<Vec3> wall_spring;  ///< tangential spring of (sphere, wall) [m]
};

/// What the lists need after a step (NeighbourList::rebuild_kind).
enum class ListUpdate { kNone, kRefresh, kRebuild };

class NeighbourList {
 public:
  /// Verlet skin [m], > 0: pairs are listed up to r_i + r_j + skin apart; the pair table
  /// holds those within r_i + r_j + inner_skin [m], 0 < inner_skin <= skin (0: = skin).
  void set_skin(double skin, double inner_skin = 0.0) {
    skin_ = skin;
    inner_skin_ = inner_skin > 0.0 && inner_skin < skin ? inner_skin : skin;
  }
  double skin() const { return skin_; }
  double inner_skin() const { return inner_skin_; }

  /// Rebuilds both lists at the current sphere positions and wall points, carrying the
  /// springs of entries that stay listed; new entries start with zero springs.
  /// \param max_radius largest sphere radius [m] (sets the cell edge 2 max_radius + skin)
  /// \pre every sphere position finite.
  void build(const SphereArrays& spheres, const std::vector<Wall>& walls, double max_radius);
  /// True once built (and not forgotten).
  bool built() const { return !pos_at_build_.empty(); }
  /// Rebuild rule (LAMMPS skin, on two levels): kRebuild when a wall moved more than skin/2
  /// since the build, or when the pair table must be refreshed (a sphere moved more than
  /// inner_skin/2 since its refresh: max_sphere_d2 [m^2]) and some sphere is more than
  /// (skin - inner_skin)/2 from its place at the outer build; kRefresh when the table alone
  /// must be refreshed; kNone otherwise. Then every pair that may touch before the next
  /// update is in the table, and every wall a sphere may reach is among its candidates.
  ListUpdate rebuild_kind(double max_sphere_d2, const std::vector<Wall>& walls,
                          const SphereArrays& spheres) const;
  /// Refreshes the pair table from the outer list at the current positions, carrying the
  /// springs and touching flags of the entries that stay (rebuild_kind() said kRefresh).
  void refresh(const SphereArrays& spheres);
  /// Sphere positions at the last build or refresh (empty before the first): the reference
  /// of the displacements the integrator measures.
  const std::vector<Vec3>& positions_at_build() const { return pos_at_build_; }
  /// Drops the lists and their history: the next build starts from zero springs.
  void forget();
  /// Puts saved springs back onto the entries of the current lists that have the same key;
  /// an entry with a non-zero spring is flagged as touching (as a carried one is).
  void restore_history(const ContactHistory& h);
  /// The current lists' springs by key.
  ContactHistory history() const;

  long n_rebuilds() const { return n_rebuilds_; }
  /// Refreshes of the pair table from the outer list (builds not counted).
  long n_refreshes() const { return n_refreshes_; }
  /// Pairs of the outer list (the pair table holds n_pairs() of them).
  std::size_t n_outer_pairs() const { return outer_j_.size(); }

  // --- pair table (CSR by i) -----------------------------------------------------------
  const std::vector<int32_t>& pair_start() const { return pair_start_; }  ///< n_spheres + 1
  const std::vector<int32_t>& pair_j() const { return pair_j_; }
  std::size_t n_pairs() const { return pair_j_.size(); }
  /// Per pair: overlapping at the last force evaluation (1) or not (0).
  std::vector<uint8_t>& pair_active() { return pair_active_; }
  const std::vector<uint8_t>& pair_active() const { return pair_active_; }
  /// Per pair: tangential spring displacement [m], the contact law's history.
  std::vector<Vec3>& pair_spring() { return pair_spring_; }
  const std::vector<Vec3>& pair_spring() const { return pair_spring_; }

  // --- wall candidates (CSR by sphere) -------------------------------------------------
  const std::vector<int32_t>& wall_start() const { return wall_start_; }  ///< n_spheres + 1
  const std::vector<int32_t>& wall_id() const { return wall_id_; }
  std::vector<Vec3>& wall_spring() { return wall_spring_; }
  const std::vector<Vec3>& wall_spring() const { return wall_spring_; }

  /// Sphere-sphere pairs of the list that overlap now.
  long n_overlapping_pairs(const SphereArrays& spheres) const;
  /// Bytes held by the lists, their history and the build references.
  std::size_t memory_bytes() const;

 private:
  void build_pairs(const SphereArrays& spheres, double max_radius);
  void build_wall_candidates(const SphereArrays& spheres, const std::vector<Wall>& walls);

  void build_table(const SphereArrays& spheres);

  double skin_ = 0.0, inner_skin_ = 0.0;
  long n_rebuilds_ = 0, n_refreshes_ = 0;
  std::vector<int32_t> outer_start_, outer_j_;  // outer list, CSR by i, j ascending
  std::vector<Vec3> pos_at_outer_build_;
  // The table being built (kept to reuse its memory).
  std::vector<int32_t> next_start_, next_j_;
  std::vector<uint8_t> next_active_;
  std::vector<Vec3> next_spring_;
  std::vector<int32_t> pair_start_, pair_j_;
  std::vector<uint8_t> pair_active_;
  std::vector<Vec3> pair_spring_;
  std::vector<int32_t> wall_start_, wall_id_;
  std::vector<Vec3> wall_spring_;
  std::vector<Vec3> pos_at_build_, wall_point_at_build_;
  CellList cells_;  // scratch of build_pairs
};

}  // namespace dem

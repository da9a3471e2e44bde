#pragma once
/// \file Filling a closed surface with spheres: inscribed candidates on the discrete medial
/// axis of the distance field (radius = distance to the surface, CGAL AABB tree), a greedy
/// maximum-coverage selection, then a local refinement of centres and radii.

#include <Eigen/Core>
#include <vector>

#include "clump/mesh.hpp"

namespace clump {

/// A sphere [length unit of its owner].
struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [unit]
  double radius = 0.0;                               ///< [unit], > 0
};

/// Settings of fill_spheres. Volumes are fractions of the mesh volume, lengths are in voxels.
struct FillOptions {
  /// Number of spheres wanted (with target_iou > 0: the most that may be used). >= 1
  int n_spheres = 100;
  /// If > 0: stop adding spheres once the grid IoU reaches this, in (0, 1).
  double target_iou = 0.0;
  /// No sphere smaller than this times the largest, in (0, 1].
  double min_radius_ratio = 0.05;
  /// Largest clump volume outside the surface the refinement may create, as a fraction of
  /// the mesh volume on the fill grid (the greedy spheres are inscribed: none). [-], >= 0
  double max_spill = 0.003;
  /// Largest protrusion of a refined sphere beyond the surface, r - d(centre), in voxels of
  /// the fill grid (the grid sees spill only at voxel centres; this bounds what it misses).
  double max_protrusion = 0.5;
  /// Weight of a voxel of spill against a voxel of newly covered volume in the refinement.
  double spill_weight = 3.0;
  /// Voxels along the longest side of the bounding box; 0 = automatic: 80, or more (up to
  /// 200) to have 20 across the thinnest side of the bounding box. >= 16
  int resolution = 0;
  /// Refine centres and radii after the greedy selection.
  bool refine = true;
  /// Sweeps of the refinement over all spheres.
  int refine_sweeps = 8;
};

/// What fill_spheres found, with its own (fill-grid) estimate of the quality.
struct FillResult {
  std::vector<Sphere> spheres;  ///< in the mesh's frame and unit
  double grid_iou = 0.0;        ///< IoU on the fill grid [-]
  double grid_spill = 0.0;      ///< clump volume outside the mesh / mesh volume, fill grid [-]
  double grid_uncovered = 0.0;  ///< mesh volume outside the clump / mesh volume, fill grid [-]
  int resolution = 0;           ///< voxels along the longest side used
  int n_candidates = 0;         ///< inscribed candidate spheres considered
  double seconds_distance = 0;  ///< wall time: grid, AABB tree and distance field [s]
  double seconds_greedy = 0;    ///< wall time: candidates and greedy selection [s]
  double seconds_refine = 0;    ///< wall time: refinement and pruning [s]
};

/// Throws std::invalid_argument naming the bad field.
void validate(const FillOptions& o);

/// Fills a closed, outward-oriented mesh with spheres (any unit; results in that unit).
/// 1. Voxel centres of a grid h = longest side / resolution are classified by ray parity; at
///    interior ones the distance to the surface d (AABB tree) is the radius of the largest
///    inscribed sphere centred there.
/// 2. Candidates: interior voxels on the discrete medial axis (no 26-neighbour's ball
///    contains theirs to within 0.2 h, cf. the distance-transform "ridge" of Angelidakis et
///    al. 2021) with d >= min_radius_ratio * max d.
/// 3. Greedy maximum coverage (lazy evaluation, exact since coverage is submodular): add the
///    candidate covering most not-yet-covered interior voxels until n_spheres, target_iou or
///    no gain.
/// 4. Refinement: coordinate search over each sphere's centre and radius, maximising covered
///    interior voxels minus spill_weight times covered exterior voxels with total spill <=
///    max_spill, no sphere protruding more than max_protrusion voxels; steps 4 h down to h/4.
/// \throws std::invalid_argument for bad options or a mesh with no interior voxel.
FillResult fill_spheres(const TriMesh& mesh, const FillOptions& options = {});

}  // namespace clump

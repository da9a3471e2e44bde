#pragma once
/// \file Quality of a clump against its source surface, with the definitions of the
/// "Metrics" section of clump/README.md (voxel volumes at 150 cells along the longest side,
/// area-weighted surface samples, mass-matched inertia), the ones CLUMP was measured with.

#include <cstdint>
#include <vector>

#include "clump/mesh.hpp"
#include "clump/sphere_fill.hpp"

namespace clump {

/// Settings of clump_metrics.
struct MetricsOptions {
  int resolution = 150;           ///< voxels along the mesh's longest side
  int n_mesh_samples = 60000;     ///< area-weighted points on the mesh surface
  int n_clump_samples = 40000;    ///< points on the spheres (only exposed ones are kept)
  std::uint64_t seed = 20240611;  ///< sampling seed
  bool error_estimate = true;     ///< repeat the voxel part at half resolution
};

/// Metrics of a clump. Volume ratios [-], distances divided by d_eq [-].
struct ClumpMetrics {
  int n_spheres = 0;
  double r_min = 0, r_max = 0;  ///< smallest and largest radius [unit]
  double d_eq = 0;              ///< equal-volume diameter of the mesh [unit]
  double volume_ratio = 0;      ///< V_clump / V_mesh (union volume, voxels)
  double iou = 0;               ///< |clump ∩ mesh| / |clump ∪ mesh|
  double spill = 0;             ///< clump volume outside the mesh / V_mesh
  double uncovered = 0;         ///< mesh volume outside the clump / V_mesh
  /// Largest change of volume_ratio, iou, spill or uncovered between resolution and half of
  /// it: an upper estimate of their discretisation error (0 if not estimated).
  double voxel_error = 0;
  double mesh_voxel_volume_error = 0;     ///< |voxel mesh volume / exact - 1|
  double mean_dev_mesh_to_clump = 0;      ///< mean distance mesh surface -> clump surface / d_eq
  double max_dev_mesh_to_clump = 0;       ///< its maximum / d_eq
  double mean_dev_clump_to_mesh = 0;      ///< exposed clump surface -> mesh surface, mean / d_eq
  double max_dev_clump_to_mesh = 0;       ///< its maximum / d_eq
  double hausdorff = 0;                   ///< larger of the two maxima / d_eq
  double inertia_error_same_density = 0;  ///< max_i |I_i(clump) / I_i(mesh) - 1|, same density
  double inertia_error_mass_matched = 0;  ///< same with the clump's mass set to the mesh's
  double sphericity_mesh = 0;             ///< Wadell sphericity of the mesh
  double sphericity_clump = 0;            ///< Wadell sphericity of the union (exposed area)
  int resolution = 0;                     ///< voxels along the longest side used
};

/// Measures a clump (spheres in the mesh's frame and unit) against a closed mesh.
/// Voxels: both solids on one grid of h = longest mesh side / resolution covering both;
/// inertia of the union from its voxels (each a small cube, I = m h^2 / 6 about its centre),
/// principal moments compared sorted. Surface: mesh points to the union boundary by the
/// union's signed distance min_k(|p - c_k| - r_k) in absolute value; exposed sphere points
/// (inside no other sphere) to the mesh surface (AABB tree).
/// \throws std::invalid_argument for no spheres or a non-positive radius.
ClumpMetrics clump_metrics(const TriMesh& mesh, const std::vector<Sphere>& spheres,
                           const MetricsOptions& options = {});

}  // namespace clump

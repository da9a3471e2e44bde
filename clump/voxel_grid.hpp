#pragma once
/// \file Regular grids of points (voxel centres) classified inside/outside a closed mesh by
/// ray parity along x, exact up to the tie rule on shared edges (each crossing counted once).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "clump/mesh.hpp"

namespace clump {

/// Voxel centres origin + h (i, j, k), i < nx, j < ny, k < nz; linear index i + nx (j + ny k).
struct VoxelGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< centre of voxel (0,0,0) [mesh unit]
  double h = 0.0;                                    ///< voxel edge [mesh unit]
  int nx = 0, ny = 0, nz = 0;                        ///< voxels per axis
  std::vector<std::uint8_t> inside;                  ///< 1 when the centre is inside the mesh

  std::size_t size() const { return std::size_t(nx) * ny * nz; }
  std::size_t index(int i, int j, int k) const {
    return i + std::size_t(nx) * (j + std::size_t(ny) * k);
  }
  Eigen::Vector3d point(int i, int j, int k) const { return origin + h * Eigen::Vector3d(i, j, k); }
};

/// A grid with edge h covering the box [lo, hi] (voxel centres from lo + h/2 on; the
/// origin is nudged by a tiny irrational fraction of h so that rays do not graze vertices),
/// with every centre classified against the closed mesh.
/// \pre mesh closed and consistently oriented; h > 0.
VoxelGrid make_voxel_grid(const TriMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          double h);

}  // namespace clump

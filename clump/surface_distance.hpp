#pragma once
/// \file Distance to a triangle surface through a CGAL AABB tree (kept out of this header).

#include <Eigen/Core>
#include <memory>

#include "clump/mesh.hpp"

namespace clump {

/// Unsigned Euclidean distance from points to a triangle surface (CGAL AABB tree with
/// accelerated distance queries). Thread-safe for concurrent queries after construction.
class SurfaceDistance {
 public:
  /// Builds the tree over the mesh's triangles. \pre mesh has faces.
  explicit SurfaceDistance(const TriMesh& mesh);
  ~SurfaceDistance();
  SurfaceDistance(const SurfaceDistance&) = delete;
  SurfaceDistance& operator=(const SurfaceDistance&) = delete;
  /// Distance from p to the closest surface point [mesh unit].
  double distance(const Eigen::Vector3d& p) const;
  /// Closest surface point to p [mesh unit].
  Eigen::Vector3d closest_point(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clump

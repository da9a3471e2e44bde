#include "clump/surface_distance.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <vector>

namespace clump {

// Simple_cartesian<double> suffices: distance queries need no exact predicates.
struct SurfaceDistance::Impl {
  using K = CGAL::Simple_cartesian<double>;
  using Triangle = K::Triangle_3;
  using Iterator = std::vector<Triangle>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  std::vector<Triangle> triangles;
  Tree tree;
};

SurfaceDistance::SurfaceDistance(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  using P = Impl::K::Point_3;
  impl_->triangles.reserve(mesh.F.rows());
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    const auto a = mesh.V.row(mesh.F(t, 0)), b = mesh.V.row(mesh.F(t, 1)),
               c = mesh.V.row(mesh.F(t, 2));
    impl_->triangles.emplace_back(P(a[0], a[1], a[2]), P(b[0], b[1], b[2]), P(c[0], c[1], c[2]));
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

SurfaceDistance::~SurfaceDistance() = default;

double SurfaceDistance::distance(const Eigen::Vector3d& p) const {
  return std::sqrt(impl_->tree.squared_distance(Impl::K::Point_3(p.x(), p.y(), p.z())));
}

Eigen::Vector3d SurfaceDistance::closest_point(const Eigen::Vector3d& p) const {
  const auto q = impl_->tree.closest_point(Impl::K::Point_3(p.x(), p.y(), p.z()));
  return {q.x(), q.y(), q.z()};
}

}  // namespace clump

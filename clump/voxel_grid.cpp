#include "clump/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clump {
namespace {

// Sign of the canonical edge function of the projected edge (u -> v) at (py, pz): the value is
// computed from the lower-index vertex so that the two faces sharing an edge get exactly
// opposite values; a zero is broken by the edge direction (Pineda-style tie rule), so a ray
// through a shared edge hits exactly one of its two faces.
inline int edge_sign(const Eigen::MatrixXd& V, int u, int v, double py, double pz) {
  const int s = u < v ? 1 : -1;
  const int a = std::min(u, v), b = std::max(u, v);
  const double ay = V(a, 1), az = V(a, 2), dy = V(b, 1) - ay, dz = V(b, 2) - az;
  const double e = dy * (pz - az) - dz * (py - ay);
  int sg;
  if (e > 0)
    sg = 1;
  else if (e < 0)
    sg = -1;
  else
    sg = (dy > 0 || (dy == 0 && dz > 0)) ? 1 : -1;
  return s * sg;
}

inline double edge_value(const Eigen::MatrixXd& V, int u, int v, double py, double pz) {
  const double ay = V(u, 1), az = V(u, 2), dy = V(v, 1) - ay, dz = V(v, 2) - az;
  return dy * (pz - az) - dz * (py - ay);
}

}  // namespace

VoxelGrid make_voxel_grid(const TriMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          double h) {
  if (!(h > 0)) throw std::invalid_argument("voxel grid: h must be > 0");
  VoxelGrid g;
  g.h = h;
  const Eigen::Vector3d ext = hi - lo;
  g.nx = std::max(1, int(std::ceil(ext.x() / h)));
  g.ny = std::max(1, int(std::ceil(ext.y() / h)));
  g.nz = std::max(1, int(std::ceil(ext.z() / h)));
  const Eigen::Vector3d nudge(0.31830988618e-4, 0.2718281828e-4, 0.1414213562e-4);
  g.origin = lo + h * (Eigen::Vector3d::Constant(0.5) + nudge);
  g.inside.assign(g.size(), 0);
  // Crossings of each (j, k) column ray with the surface, as x coordinates.
  std::vector<std::vector<double>> cross(std::size_t(g.ny) * g.nz);
  const Eigen::MatrixXd& V = mesh.V;
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    const int v0 = mesh.F(t, 0), v1 = mesh.F(t, 1), v2 = mesh.F(t, 2);
    const double ymin = std::min({V(v0, 1), V(v1, 1), V(v2, 1)});
    const double ymax = std::max({V(v0, 1), V(v1, 1), V(v2, 1)});
    const double zmin = std::min({V(v0, 2), V(v1, 2), V(v2, 2)});
    const double zmax = std::max({V(v0, 2), V(v1, 2), V(v2, 2)});
    const int j0 = std::max(0, int(std::ceil((ymin - g.origin.y()) / h)));
    const int j1 = std::min(g.ny - 1, int(std::floor((ymax - g.origin.y()) / h)));
    const int k0 = std::max(0, int(std::ceil((zmin - g.origin.z()) / h)));
    const int k1 = std::min(g.nz - 1, int(std::floor((zmax - g.origin.z()) / h)));
    for (int k = k0; k <= k1; ++k) {
      const double pz = g.origin.z() + h * k;
      for (int j = j0; j <= j1; ++j) {
        const double py = g.origin.y() + h * j;
        const int s0 = edge_sign(V, v1, v2, py, pz);
        const int s1 = edge_sign(V, v2, v0, py, pz);
        const int s2 = edge_sign(V, v0, v1, py, pz);
        if (s0 != s1 || s1 != s2) continue;
        const double w0 = edge_value(V, v1, v2, py, pz), w1 = edge_value(V, v2, v0, py, pz),
                     w2 = edge_value(V, v0, v1, py, pz);
        const double w = w0 + w1 + w2;
        if (w == 0) continue;  // edge-on triangle
        cross[j + std::size_t(g.ny) * k].push_back((w0 * V(v0, 0) + w1 * V(v1, 0) + w2 * V(v2, 0)) /
                                                   w);
      }
    }
  }
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      auto& c = cross[j + std::size_t(g.ny) * k];
      if (c.size() < 2) continue;
      std::sort(c.begin(), c.end());
      for (std::size_t m = 0; m + 1 < c.size(); m += 2) {
        const int i0 = std::max(0, int(std::ceil((c[m] - g.origin.x()) / h)));
        const int i1 = std::min(g.nx - 1, int(std::floor((c[m + 1] - g.origin.x()) / h)));
        for (int i = i0; i <= i1; ++i) g.inside[g.index(i, j, k)] = 1;
      }
    }
  return g;
}

}  // namespace clump

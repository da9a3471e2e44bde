#include "clump/mesh.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace clump {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

double signed_volume_of(const TriMesh& m) {
  double v = 0;
  const Eigen::RowVector3d s =
      m.V.rows() ? Eigen::RowVector3d(m.V.colwise().mean()) : Eigen::RowVector3d::Zero();
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const Eigen::Vector3d a = (m.V.row(m.F(t, 0)) - s).transpose();
    const Eigen::Vector3d b = (m.V.row(m.F(t, 1)) - s).transpose();
    const Eigen::Vector3d c = (m.V.row(m.F(t, 2)) - s).transpose();
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

// Face components by shared edges; returns a label per face and the count.
int face_components(const TriMesh& m, std::vector<int>& label) {
  const int nf = static_cast<int>(m.F.rows());
  std::unordered_map<std::uint64_t, std::vector<int>> edge_faces;
  edge_faces.reserve(nf * 2);
  for (int t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) edge_faces[edge_key(m.F(t, k), m.F(t, (k + 1) % 3))].push_back(t);
  label.assign(nf, -1);
  int n = 0;
  std::vector<int> stack;
  for (int s = 0; s < nf; ++s) {
    if (label[s] >= 0) continue;
    label[s] = n;
    stack.push_back(s);
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k)
        for (int u : edge_faces[edge_key(m.F(t, k), m.F(t, (k + 1) % 3))])
          if (label[u] < 0) {
            label[u] = n;
            stack.push_back(u);
          }
    }
    ++n;
  }
  return n;
}

TriMesh drop_unused(const TriMesh& m) {
  std::vector<int> map(m.V.rows(), -1);
  int n = 0;
  for (Eigen::Index t = 0; t < m.F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (map[m.F(t, k)] < 0) map[m.F(t, k)] = n++;
  TriMesh out;
  out.V.resize(n, 3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (map[i] >= 0) out.V.row(map[i]) = m.V.row(i);
  out.F.resize(m.F.rows(), 3);
  for (Eigen::Index t = 0; t < m.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) out.F(t, k) = map[m.F(t, k)];
  return out;
}

TriMesh flipped(TriMesh m) {
  m.F.col(1).swap(m.F.col(2));
  return m;
}

// Largest component by absolute enclosed volume (with repair: scan debris is dropped).
TriMesh largest_component(const TriMesh& m, int& n_dropped) {
  std::vector<int> label;
  const int n = face_components(m, label);
  n_dropped = n - 1;
  if (n <= 1) return m;
  int best = 0;
  double best_v = -1;
  for (int c = 0; c < n; ++c) {
    TriMesh part;
    part.V = m.V;
    std::vector<int> faces;
    for (int t = 0; t < static_cast<int>(label.size()); ++t)
      if (label[t] == c) faces.push_back(t);
    part.F.resize(faces.size(), 3);
    for (std::size_t i = 0; i < faces.size(); ++i) part.F.row(i) = m.F.row(faces[i]);
    const double v = std::abs(signed_volume_of(part));
    if (v > best_v) best_v = v, best = c;
  }
  TriMesh out;
  out.V = m.V;
  std::vector<int> faces;
  for (int t = 0; t < static_cast<int>(label.size()); ++t)
    if (label[t] == best) faces.push_back(t);
  out.F.resize(faces.size(), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) out.F.row(i) = m.F.row(faces[i]);
  return drop_unused(out);
}

TriMesh cgal_repair(const TriMesh& in, const std::string& name) {
  std::vector<Point> points(in.V.rows());
  for (Eigen::Index i = 0; i < in.V.rows(); ++i)
    points[i] = Point(in.V(i, 0), in.V(i, 1), in.V(i, 2));
  std::vector<std::vector<std::size_t>> polygons(in.F.rows());
  for (Eigen::Index t = 0; t < in.F.rows(); ++t)
    polygons[t] = {static_cast<std::size_t>(in.F(t, 0)), static_cast<std::size_t>(in.F(t, 1)),
                   static_cast<std::size_t>(in.F(t, 2))};
  PMP::repair_polygon_soup(points, polygons);
  if (!PMP::orient_polygon_soup(points, polygons))
    throw std::invalid_argument(name +
                                ": non-manifold surface (vertices shared by separate "
                                "sheets); cannot be repaired into a solid");
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  PMP::stitch_borders(sm);
  std::vector<SurfaceMesh::Halfedge_index> borders;
  PMP::extract_boundary_cycles(sm, std::back_inserter(borders));
  for (auto h : borders) {
    std::vector<SurfaceMesh::Face_index> patch;
    PMP::triangulate_hole(sm, h, std::back_inserter(patch));
  }
  if (!CGAL::is_closed(sm))
    throw std::invalid_argument(name + ": open surface; its holes could not be filled");
  if (!PMP::is_outward_oriented(sm)) PMP::reverse_face_orientations(sm);
  std::map<SurfaceMesh::Vertex_index, int> vid;
  TriMesh out;
  out.V.resize(sm.number_of_vertices(), 3);
  int n = 0;
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.V.row(n) << p.x(), p.y(), p.z();
    vid[v] = n++;
  }
  out.F.resize(sm.number_of_faces(), 3);
  int t = 0;
  for (auto f : sm.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) out.F(t, k) = vid[v];
      ++k;
    }
    if (k != 3) throw std::invalid_argument(name + ": repair left a non-triangular face");
    ++t;
  }
  return out;
}

}  // namespace

std::string MeshReport::describe() const {
  if (ok()) return "closed, oriented";
  std::ostringstream s;
  if (n_faces == 0) return "empty (no faces)";
  const char* sep = "";
  auto item = [&](int n, const char* what) {
    if (n > 0) {
      s << sep << n << " " << what;
      sep = ", ";
    }
  };
  item(n_border_edges, "border edges (open surface)");
  item(n_nonmanifold_edges, "non-manifold edges (3+ faces)");
  item(n_misoriented_edges, "inconsistently oriented edges");
  item(n_degenerate_faces, "degenerate faces");
  if (n_components > 1) item(n_components, "components");
  if (*sep == '\0' && !(signed_volume > 0)) s << "encloses no positive volume (inward-oriented)";
  return s.str();
}

MeshReport check_mesh(const TriMesh& m) {
  MeshReport r;
  r.n_faces = static_cast<int>(m.F.rows());
  std::vector<char> used(m.V.rows(), 0);
  for (Eigen::Index t = 0; t < m.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(t, k);
      if (v < 0 || v >= m.V.rows()) throw std::invalid_argument("mesh: face index out of range");
      used[v] = 1;
    }
  r.n_vertices = static_cast<int>(std::count(used.begin(), used.end(), 1));
  if (r.n_faces == 0) return r;
  // Directed-edge counts: a closed oriented 2-manifold has every edge once in each direction.
  std::unordered_map<std::uint64_t, std::array<int, 2>> edges;
  edges.reserve(r.n_faces * 2);
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const int a = m.F(t, 0), b = m.F(t, 1), c = m.F(t, 2);
    const Eigen::Vector3d ab = (m.V.row(b) - m.V.row(a)).transpose();
    const Eigen::Vector3d ac = (m.V.row(c) - m.V.row(a)).transpose();
    if (a == b || b == c || a == c || ab.cross(ac).squaredNorm() == 0.0) ++r.n_degenerate_faces;
    for (int k = 0; k < 3; ++k) {
      const int u = m.F(t, k), v = m.F(t, (k + 1) % 3);
      edges[edge_key(u, v)][u < v ? 0 : 1] += 1;
    }
  }
  for (const auto& [key, c] : edges) {
    const int total = c[0] + c[1];
    if (total == 1)
      ++r.n_border_edges;
    else if (total > 2)
      ++r.n_nonmanifold_edges;
    else if (c[0] != 1)
      ++r.n_misoriented_edges;
  }
  std::vector<int> label;
  r.n_components = face_components(m, label);
  r.signed_volume = signed_volume_of(m);
  return r;
}

TriMesh weld_vertices(const TriMesh& m) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> map(m.V.rows());
  std::vector<std::array<double, 3>> pts;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const std::array<double, 3> p{m.V(i, 0), m.V(i, 1), m.V(i, 2)};
    auto [it, inserted] = index.emplace(p, static_cast<int>(pts.size()));
    if (inserted) pts.push_back(p);
    map[i] = it->second;
  }
  TriMesh out;
  out.V.resize(pts.size(), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) out.V.row(i) << pts[i][0], pts[i][1], pts[i][2];
  out.F = m.F;
  for (Eigen::Index t = 0; t < out.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) out.F(t, k) = map[m.F(t, k)];
  return drop_unused(out);
}

TriMesh validate_mesh(const TriMesh& mesh, const std::string& name, const RepairOptions& options) {
  if (mesh.F.rows() == 0 || mesh.V.rows() == 0)
    throw std::invalid_argument(name + ": empty mesh (no triangles)");
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    if (!mesh.V.row(i).allFinite())
      throw std::invalid_argument(name + ": vertex " + std::to_string(i) + " is not finite");
  TriMesh m = weld_vertices(mesh);
  MeshReport r = check_mesh(m);
  if (r.ok()) return m;
  // A closed, consistent mesh that is merely inside-out: flipping is not a repair.
  if (r.n_faces > 0 && r.n_border_edges == 0 && r.n_nonmanifold_edges == 0 &&
      r.n_misoriented_edges == 0 && r.n_degenerate_faces == 0 && r.n_components == 1 &&
      r.signed_volume < 0)
    return flipped(m);
  if (!options.repair)
    throw std::invalid_argument(name + ": not a closed solid surface: " + r.describe() +
                                " (try --repair)");
  int dropped = 0;
  m = cgal_repair(m, name);
  m = largest_component(m, dropped);
  r = check_mesh(m);
  if (r.ok()) return m;
  if (r.n_degenerate_faces > 0 && r.n_border_edges == 0 && r.n_nonmanifold_edges == 0 &&
      r.n_misoriented_edges == 0 && r.signed_volume > 0) {
    // Zero-area slivers do not change volume, inertia or distances: keep them.
    return m;
  }
  throw std::invalid_argument(name + ": still not a closed solid after repair: " + r.describe());
}

double surface_area(const TriMesh& m) {
  double a = 0;
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const Eigen::Vector3d p = m.V.row(m.F(t, 0)).transpose();
    const Eigen::Vector3d q = m.V.row(m.F(t, 1)).transpose();
    const Eigen::Vector3d s = m.V.row(m.F(t, 2)).transpose();
    a += 0.5 * (q - p).cross(s - p).norm();
  }
  return a;
}

Eigen::Matrix<double, 2, 3> bounding_box(const TriMesh& m) {
  Eigen::Matrix<double, 2, 3> b;
  b.row(0) = m.V.colwise().minCoeff();
  b.row(1) = m.V.colwise().maxCoeff();
  return b;
}

TriMesh transformed(const TriMesh& mesh, const Eigen::Matrix3d& rotation,
                    const Eigen::Vector3d& origin, double scale) {
  TriMesh out = mesh;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    out.V.row(i) = (scale * (rotation * (mesh.V.row(i).transpose() - origin))).transpose();
  return out;
}

}  // namespace clump

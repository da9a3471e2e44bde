#pragma once
/// \file Triangle surface meshes as plain data (libigl style V/F matrices), their checks and
/// CGAL repairs. CGAL stays in mesh.cpp.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace clump {

/// A triangle surface mesh. Units are those of its source (see the owner's length unit).
struct TriMesh {
  Eigen::MatrixXd V;  ///< #V by 3 vertex positions [length unit of the source]
  Eigen::MatrixXi F;  ///< #F by 3 vertex indices, counter-clockwise seen from outside
};

/// Result of check_mesh: what is wrong with a mesh, if anything.
struct MeshReport {
  int n_vertices = 0;           ///< used vertices
  int n_faces = 0;              ///< faces
  int n_border_edges = 0;       ///< edges with only one face (holes)
  int n_nonmanifold_edges = 0;  ///< edges with three or more faces
  int n_misoriented_edges = 0;  ///< edges whose two faces traverse them the same way
  int n_degenerate_faces = 0;   ///< faces with a repeated index or zero area
  int n_components = 0;         ///< connected components (by shared edges)
  double signed_volume = 0.0;   ///< by the divergence theorem [unit^3]; > 0 if outward
  /// True when closed, edge-manifold, consistently and outwardly oriented, non-degenerate,
  /// one component.
  bool ok() const {
    return n_faces > 0 && n_border_edges == 0 && n_nonmanifold_edges == 0 &&
           n_misoriented_edges == 0 && n_degenerate_faces == 0 && n_components == 1 &&
           signed_volume > 0;
  }
  /// One line saying what is wrong ("closed, oriented" when ok()).
  std::string describe() const;
};

/// Combinatorial checks of a mesh (pure index arithmetic, no CGAL).
MeshReport check_mesh(const TriMesh& mesh);

/// Options of validate_mesh.
struct RepairOptions {
  bool repair = false;  ///< try CGAL repairs: stitch borders, fill holes, re-orient outward
};

/// Welds coincident vertices, drops unused ones, checks the mesh and (with options.repair)
/// repairs it with CGAL (polygon-soup orientation, border stitching, hole triangulation
/// (Liepa 2003), orientation to bound a volume). Flips an inward-oriented closed mesh.
/// \param name  file or mesh name used in messages
/// \returns a closed, consistently outward-oriented, edge-manifold single-component mesh
/// \throws std::invalid_argument naming `name` and the defect when it is empty, open,
///         non-manifold, self-inconsistent or in several pieces and cannot (or may not) be
///         repaired.
TriMesh validate_mesh(const TriMesh& mesh, const std::string& name,
                      const RepairOptions& options = {});

/// Merges vertices at exactly the same position and removes unreferenced vertices.
TriMesh weld_vertices(const TriMesh& mesh);

/// Total surface area [unit^2].
double surface_area(const TriMesh& mesh);

/// Axis-aligned bounding box: row 0 minimum, row 1 maximum [unit].
Eigen::Matrix<double, 2, 3> bounding_box(const TriMesh& mesh);

/// Applies x -> R (x - origin) * scale to every vertex.
TriMesh transformed(const TriMesh& mesh, const Eigen::Matrix3d& rotation,
                    const Eigen::Vector3d& origin, double scale);

}  // namespace clump

#pragma once
/// \file Exact mass properties of a closed triangle mesh (solid polyhedron of uniform density)
/// by the divergence theorem: Mirtich (1996) as simplified by Eberly, "Polyhedral Mass
/// Properties (Revisited)", Geometric Tools (2002, rev. 2009).

#include <Eigen/Core>

#include "clump/mesh.hpp"

namespace clump {

/// Mass properties of a uniform solid. Lengths in the unit L of the input, mass in M.
struct MassProperties {
  double volume = 0.0;                                       ///< [L^3]
  double mass = 0.0;                                         ///< density * volume [M]
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< [L], input frame
  /// Inertia tensor about the centre of mass, input frame axes [M L^2] (positive products
  /// of inertia convention: I_xy = -∫ x y dm).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  ///< ascending [M L^2]
  /// Columns are the principal axes (right-handed), matching principal_moments.
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();
};

/// Mass properties of the solid bounded by a closed, outward-oriented triangle mesh.
/// Exact for the polyhedron up to rounding (vertices are shifted to their mean first so that
/// far-from-origin meshes keep their digits).
/// \param density  uniform density [M/L^3], > 0
/// \throws std::invalid_argument when the mesh is empty, density <= 0 or the volume <= 0
///         (open or inward-oriented mesh).
MassProperties mesh_mass_properties(const TriMesh& mesh, double density = 1.0);

/// Fills principal_moments and principal_axes from inertia (Eigen's self-adjoint solver).
void compute_principal(MassProperties& mp);

/// Wadell sphericity of a solid: pi^(1/3) (6 V)^(2/3) / A (Wadell 1935). [-]
double wadell_sphericity(double volume, double area);

/// Diameter of the sphere of equal volume: (6 V / pi)^(1/3) [L].
double equal_volume_diameter(double volume);

}  // namespace clump

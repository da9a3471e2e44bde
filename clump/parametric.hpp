#pragma once
/// \file Closed triangle surfaces built from numbers: the five parametric particle classes,
/// lofts through stacked outlines (the study's CAD step), the intersection of a plan and a
/// side silhouette's extrusions, and icospheres. All outward-oriented, in the unit of the
/// dimensions given (say which when you store them; clump templates use metres).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "clump/mesh.hpp"
#include "core/shape_class.hpp"

namespace clump {

/// The study's five particle shape classes, their names and order: core/shape_class.hpp.
using core::parse_shape_class;
using core::ShapeClass;
using core::to_string;

/// Settings of the parametric surfaces.
struct ParametricOptions {
  /// Edge-rounding radius as a fraction of S/2, in (0, 1]: 1 gives fully rounded edges.
  double rounding = 0.2;
  int prism_sides =
      3;              ///< sides of the prism's cross-section (regular n-gon fitted to I x S), >= 3
  int n_around = 64;  ///< points around each cross-section, >= 12
  int subdivisions = 4;  ///< icosphere subdivisions for the ellipsoid (20 * 4^n faces)
};

/// A closed surface of class cls with overall dimensions L >= I >= S > 0 along x, y, z
/// [any length unit], centred at the origin. Cone: elliptic base I x S at x = -L/2, rounded
/// apex at +L/2. Prism: regular n-gon cross-section fitted to I x S, extruded along x.
/// Sheet: flat plate, rounded box L x I x S. Cylinder: elliptic section I x S, axis x.
/// Ellipsoid: semi-axes L/2, I/2, S/2. Edges and ends are rounded by
/// rho = rounding * S / 2 (Minkowski sum of a shrunk core with a ball, exact for the prism,
/// sheet and cylinder body; the cone's flank is offset normal to its axis).
/// \throws std::invalid_argument unless L >= I >= S > 0 and the options are valid.
TriMesh make_parametric_mesh(ShapeClass cls, double L, double I, double S,
                             const ParametricOptions& options = {});

/// Unit-radius icosphere (vertices on the sphere), 20 * 4^subdivisions faces.
TriMesh make_icosphere(int subdivisions);

/// Loft through closed outlines stacked along z (the study's CAD step).
/// \param outlines  each #P by 2 (x, y) points of a closed, simple outline, star-shaped
///                  about its centroid (either orientation); resampled to n_around points
/// \param heights   z of each outline, strictly increasing, same count as outlines (>= 2)
/// Caps are flat fans from the end outlines' centroids.
/// \throws std::invalid_argument on bad input.
TriMesh loft_outlines(const std::vector<Eigen::MatrixX2d>& outlines,
                      const std::vector<double>& heights, int n_around = 64);

/// The intersection of the extrusion of a plan silhouette (x, y) along z with the extrusion of
/// a side silhouette (x, z) along y, as a loft of n_sections cross-sections along x. Exact
/// where every line x = const crosses each silhouette in one interval (x-monotone outlines,
/// e.g. convex ones); otherwise the interval's hull is used. Sections are superellipses
/// |y/a|^p + |z/b|^p = 1 inscribed in the rectangles of the two intervals: p = 8 (the
/// default) slightly rounded edges, 2 an ellipse, 1 a rhombus.
/// \throws std::invalid_argument if the silhouettes' x ranges do not overlap or p < 1.
TriMesh loft_silhouettes(const Eigen::MatrixX2d& plan_xy, const Eigen::MatrixX2d& side_xz,
                         int n_sections = 48, int n_around = 48, double section_exponent = 8);

/// Resamples a closed outline to n points equally spaced by arc length, counter-clockwise,
/// starting where the ray from the centroid along +x leaves it. #n by 2.
Eigen::MatrixX2d resample_outline(const Eigen::MatrixX2d& outline, int n);

}  // namespace clump

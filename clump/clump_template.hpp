#pragma once
/// \file Clump templates: spheres in the body frame [m] with the exact mass properties of the
/// source surface, the fill metrics and where it came from. The DEM reads them as JSON
/// (docs/scenario.md, "Clump template JSON").

#include <Eigen/Core>
#include <string>
#include <vector>

#include "clump/mass_properties.hpp"
#include "clump/mesh.hpp"
#include "clump/metrics.hpp"
#include "clump/parametric.hpp"
#include "clump/sphere_fill.hpp"

namespace clump {

/// Where a template came from (recorded in its JSON "source").
struct TemplateSource {
  std::string kind;             ///< "mesh", "parametric", "library"
  std::string file;             ///< source mesh or library file ("" if none)
  std::string mesh_unit = "m";  ///< length unit of the source coordinates
  double unit_to_m = 1.0;       ///< metres per source unit
  std::string shape_class;      ///< parametric class name, if any
  Eigen::Vector3d dimensions_m = Eigen::Vector3d::Zero();  ///< L, I, S of the source [m]
  int n_faces = 0;                                         ///< faces of the source surface
  /// Body frame: x_body = rotation * (x_source * unit_to_m - origin_m).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< source centre of mass [m]
};

/// A clump template in SI units, body frame at the source's centre of mass.
struct ClumpTemplate {
  std::string name;
  std::vector<Sphere> spheres;  ///< body frame [m]
  double density = 2650.0;      ///< [kg/m^3]
  MassProperties mass;          ///< of the source surface, body frame, [m, kg]
  bool has_metrics = false;
  ClumpMetrics metrics;  ///< distances already divided by d_eq; r_min/r_max [m]
  FillResult fill;       ///< the fill's own grid estimates
  TemplateSource source;
  double build_seconds = 0.0;    ///< wall time of mass properties + fill [s]
  double metrics_seconds = 0.0;  ///< wall time of the metrics [s]
};

/// Settings of build_template.
struct TemplateOptions {
  std::string name = "clump";
  double density = 2650.0;      ///< [kg/m^3], > 0
  bool principal_axes = false;  ///< rotate the body frame onto the principal axes
  bool compute_metrics = true;  ///< measure the clump (CLUMP_BASELINE.md definitions)
  FillOptions fill;
  MetricsOptions metrics;
};

/// Builds a template from a validated closed mesh whose coordinates are in a unit of
/// source.unit_to_m metres: scales to metres, moves the origin to the exact centre of mass
/// (optionally rotates to principal axes), fills, measures.
/// \throws std::invalid_argument for bad options.
ClumpTemplate build_template(const TriMesh& mesh, TemplateSource source,
                             const TemplateOptions& options);

/// A template for a parametric class from its dimensions L >= I >= S [m], for the particle
/// factory: a coarse surface (about 2k faces), a 48-voxel fill grid and no metrics, so it
/// takes well under a second for 10-30 spheres.
/// \throws std::invalid_argument for bad dimensions or n_spheres < 1.
ClumpTemplate make_parametric_template(ShapeClass cls, double L, double I, double S, int n_spheres,
                                       const ParametricOptions& shape = {},
                                       double density = 2650.0);

/// Metres per unit for "m", "cm", "mm", "um" (or "µm"), "in", "ft" and "1"/"unitless"/"none"
/// (1, stored as is). \throws std::invalid_argument otherwise.
double length_unit_to_m(const std::string& unit);

}  // namespace clump

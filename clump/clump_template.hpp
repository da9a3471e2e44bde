#pragma once
/// \file Clump templates: spheres in the body frame [m] with the exact mass properties of the
/// source surface, the fill metrics and where it came from. Their file (JSON, read by the DEM;
/// docs/scenario.md, "Clump template JSON") is core/clump_template.hpp's.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "clump/mass_properties.hpp"
#include "clump/mesh.hpp"
#include "clump/metrics.hpp"
#include "clump/parametric.hpp"
#include "clump/sphere_fill.hpp"
#include "core/clump_template.hpp"

namespace clump {

/// Where a template came from (recorded in its JSON "source"): core's record.
using TemplateSource = core::TemplateSource;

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
/// The same with the fill's settings given (n_spheres, target_iou, min_radius_ratio, ...);
/// resolution 0 means the 48-voxel grid above. \throws std::invalid_argument for bad fill
/// settings or dimensions.
ClumpTemplate make_parametric_template(ShapeClass cls, double L, double I, double S,
                                       const FillOptions& fill, const ParametricOptions& shape = {},
                                       double density = 2650.0);

/// The template as its JSON file holds it (core/clump_template.hpp); write the file with
/// core::template_to_json(to_record(t)).
core::ClumpTemplateRecord to_record(const ClumpTemplate& t);

/// Conversions between Eigen and core's plain 3-vectors and row-major 3 x 3 matrices.
Eigen::Vector3d to_eigen(const core::Vec3d& v);
Eigen::Matrix3d to_eigen(const core::Mat3d& m);
core::Vec3d to_array(const Eigen::Vector3d& v);
core::Mat3d to_array(const Eigen::Matrix3d& m);

}  // namespace clump

#pragma once
/// \file Parametric overlapping-sphere templates for the five gangue shape classes of the
/// source study (ellipsoid, cone, sheet, prism, cylinder), built from the particle's three
/// dimensions L >= I >= S.
///
/// A stand-in until clump/'s `make_parametric_template` lands: spheres on a grid in the
/// L-I mid-plane (x along L, y along I) following the class's profile along L. A round-ish
/// section (I < 1.5 S) gets one row of spheres of radius sqrt(t w) (t, w the section's half
/// thickness and half width: the section's area is kept); a flat one (sheet) rows of radius t
/// spread over the width. The end spheres touch x = +-L/2. Mass properties are computed by
/// the caller once per shape at unit size and scaled (mass ~ s^3, inertia ~ s^5).

#include <array>
#include <string>
#include <string_view>

#include "dem/system.hpp"

namespace pipelines {

enum class ShapeClass { kEllipsoid = 0, kCone, kSheet, kPrism, kCylinder };
inline constexpr int kShapeClasses = 5;
/// "ellipsoid", "cone", "sheet", "prism", "cylinder".
std::string_view shape_name(ShapeClass c);
/// Inverse of shape_name. \throws std::invalid_argument listing the five names.
ShapeClass shape_from_name(std::string_view name);

/// Resolution of a parametric template.
struct TemplateResolution {
  int spheres_along = 3;  ///< spheres along L [-], >= 1
  int max_rows = 3;       ///< at most this many rows across I [-], >= 1
  /// Largest centre spacing along L in mid-section radii [-], > 0 (more spheres if needed).
  double max_spacing = 1.5;
  /// Smallest sphere radius as a fraction of S/2 [-], in (0, 1]: cone tips and rounded ends
  /// are truncated there so one thin sphere does not dictate the time step.
  double min_radius_fraction = 0.6;
};

/// Template of class c with dimensions L >= I >= S [m] (centred at the origin, L along x,
/// I along y, S along z). has_mass_properties = false (the DEM integrates the union).
/// \throws std::invalid_argument unless L >= I >= S > 0 and the resolution is valid.
dem::BodyTemplate make_shape_template(ShapeClass c, double L, double I, double S,
                                      const TemplateResolution& res = {});

/// Scales a template (centres, radii and, when present, mass properties) by s [-] > 0.
dem::BodyTemplate scaled_template(const dem::BodyTemplate& t, double s);

/// Axis-aligned half-extents of a template about its origin [m] (x, y, z).
dem::Vec3 template_half_extents(const dem::BodyTemplate& t);
/// Largest distance from the template origin to a sphere surface [m].
double template_bounding_radius(const dem::BodyTemplate& t);

}  // namespace pipelines

#pragma once
/// \file Shape indices of one particle outline: dimensions L >= I (>= S when a thickness is
/// known), elongation, flatness, Zingg class, circularity, solidity, convexity,
/// rectangularity, corner roundness (Zheng & Hryciw 2015) and radius angularity (Masad et al.).

#include <optional>
#include <string>

#include "shape/contour.hpp"

namespace shape {

/// Zingg (1935) form classes from I/L and S/I with the 2/3 limits.
enum class Zingg {
  kUnknown,  ///< no thickness given
  kEquant,   ///< I/L > 2/3, S/I > 2/3 (spheroid)
  kDisc,     ///< I/L > 2/3, S/I <= 2/3 (oblate)
  kRod,      ///< I/L <= 2/3, S/I > 2/3 (prolate)
  kBlade,    ///< I/L <= 2/3, S/I <= 2/3
};
/// "unknown", "equant", "disc", "rod" or "blade".
std::string to_string(Zingg z);
/// Zingg class of I/L and S/I; kUnknown if flatness is not finite.
Zingg zingg_class(double elongation, double flatness);

/// Indices of a plan-view outline. Lengths are in the outline's unit (u), areas in u^2.
struct ShapeIndices {
  double area = 0;                 ///< A [u^2]
  double perimeter = 0;            ///< P [u]
  double equivalent_diameter = 0;  ///< d_eq = sqrt(4 A / pi) [u]
  /// L: extent orthogonal to the minimum Feret width, i.e. along the calipers giving I [u]
  double length = 0;
  double width = 0;                 ///< I: minimum Feret width (rotating calipers) [u]
  double thickness = 0;             ///< S [u]; NaN when not known (plan view only)
  double feret_max = 0;             ///< largest caliper diameter [u]
  double feret_min = 0;             ///< smallest caliper diameter [u]
  double inscribed_radius = 0;      ///< largest inscribed circle [u]
  double circumscribed_radius = 0;  ///< smallest enclosing circle [u]
  double elongation = 0;            ///< I/L [-]
  double flatness = 0;              ///< S/I [-]; NaN when S is not known
  Zingg zingg = Zingg::kUnknown;
  double circularity = 0;     ///< 4 pi A / P^2 [-] (1 for a disk)
  double solidity = 0;        ///< A / A_hull [-]
  double convexity = 0;       ///< P_hull / P [-]
  double rectangularity = 0;  ///< A / (L I) [-]: 1 rectangle, pi/4 ellipse, 1/2 triangle
  double circle_ratio = 0;    ///< inscribed / circumscribed radius [-] (Santamarina & Cho)
  double roundness = 0;       ///< Zheng & Hryciw (2015) corner roundness [-], 1 = no corner
  int n_corners = 0;          ///< corners found by the roundness algorithm
  double angularity = 0;      ///< radius angularity: mean |R - R_ee| / R_ee over 72 rays [-]
};

/// Computes every index. `inscribed_radius` (>= 0) is used when given (e.g. from the mask),
/// otherwise computed from the outline; `thickness` > 0 sets S (and flatness, Zingg).
/// \throws std::invalid_argument for an outline with fewer than 3 points or zero area.
ShapeIndices shape_indices(const Outline& outline, std::optional<double> thickness = {},
                           double inscribed_radius = -1);

/// Corner roundness after Zheng & Hryciw (2015, Geotechnique 65(6), sec. "Roundness"), which
/// computes Wadell's (1932) R = mean(r_corner) / r_inscribed: the outline is smoothed (Gaussian,
/// sigma = `smooth` x perimeter, standing in for their LOESS), resampled at 256 points and
/// curvature-scanned with three-point circles reaching `span` samples each side; corners are
/// runs of convex points whose radius of curvature is below the inscribed radius; each corner's
/// radius is a least-squares (Kasa) circle fit to its run, capped at r_inscribed.
/// Returns {R, number of corners}; R = 1 when there is no corner. The defaults were chosen on
/// the red-board pebbles against the 2D Roundness Toolbox's Wadell values (correlation 0.75,
/// mean |difference| 0.09, tests/shape/reference_photos_test.cpp).
/// `span` = half-width of the three-point circles in samples of 256; `smooth` = Gaussian
/// smoothing before the scan as a fraction of the perimeter (Zheng & Hryciw smooth by LOESS).
std::pair<double, int> corner_roundness(const Outline& outline, double inscribed_radius,
                                        int span = 12, double smooth = 0.02);

/// Radius angularity (Masad et al. 2001; AIMS radius angularity index divided by its 72 rays):
/// mean over theta = 0, 5, ..., 355 deg of |R(theta) - R_ee(theta)| / R_ee(theta), with R the
/// centroid-to-outline distance and R_ee that of the moment-equivalent ellipse of equal area.
/// 0 for an ellipse, grows with corners.
double radius_angularity(const Outline& outline);

}  // namespace shape

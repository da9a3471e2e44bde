#pragma once
/// \file The angle of repose from a heap's surface (docs/repose.md, "The angle"): pure
/// geometry on sphere centres and radii, no DEM state.
///
/// 1. Surface profiles: the heap is cut into `n_sectors` equal azimuthal sectors about the
///    vertical axis through `centre`; in each, sphere tops (centre z + radius) are binned by
///    their radial distance r from the axis (bins of `bin_width` from r = 0) and each bin keeps
///    its highest top, at that sphere's own (r, z_top). The profile runs from the bin of the
///    sector's highest top outward (inside it is the crest, where a narrow wedge near the axis
///    may hold only a low sphere) and ends at the first empty bin: particles beyond a gap are
///    stragglers that rolled away, not the heap.
/// 2. Flank fit: the least-squares line z = a + b r through a profile's points whose height
///    above the base lies in [low, high] x the heap height; the angle is atan(-b). A line that
///    does not fall outward (b >= 0) is no flank: the sector has no fit.
/// 3. Over the sectors: mean and standard deviation (n - 1) of the angles; sectors k and
///    k + N/2 are the two sides of one vertical section.

#include <optional>
#include <vector>

#include "dem/vec3.hpp"

namespace pipelines {

/// A point of a surface profile: radial distance from the axis and height.
struct ProfilePoint {
  double r = 0;  ///< [m]
  double z = 0;  ///< sphere top [m]
};

/// One azimuthal sector's profile, points in increasing r.
struct SectorProfile {
  double azimuth_lo = 0, azimuth_hi = 0;  ///< sector bounds, from +x counter-clockwise [rad]
  std::vector<ProfilePoint> points;
};

/// The surface profiles of a heap.
/// \param centres  sphere centres [m]
/// \param radii    sphere radii [m], as many as centres
/// \param centre   a point on the vertical axis of the heap (its z is ignored) [m]
/// \param n_sectors >= 1, \param bin_width > 0 [m]
/// \throws std::invalid_argument (sizes differ, n_sectors < 1, bin_width <= 0).
std::vector<SectorProfile> surface_profiles(const std::vector<dem::Vec3>& centres,
                                            const std::vector<double>& radii,
                                            const dem::Vec3& centre, int n_sectors,
                                            double bin_width);

/// A least-squares line through a profile's flank.
struct FlankFit {
  double slope = 0;             ///< dz/dr [-] (negative on a heap)
  double intercept = 0;         ///< z at r = 0 [m]
  double angle = 0;             ///< atan(-slope) [rad]
  int n_points = 0;             ///< points used
  double r_min = 0, r_max = 0;  ///< radial extent of the points used [m]
  double rms_residual = 0;      ///< rms of z - line [m]
};

/// Fits z = a + b r to the points with z in [z_low, z_high] [m]. Empty when fewer than 3
/// points qualify, they all share one r (no line), or the line does not fall outward (b >= 0:
/// no flank, an angle <= 0).
std::optional<FlankFit> fit_flank(const std::vector<ProfilePoint>& points, double z_low,
                                  double z_high);

/// Where a fitted flank meets the height z_base [m]: the heap's foot radius [m]; empty for a
/// line that does not fall (slope >= 0).
std::optional<double> foot_radius(const FlankFit& fit, double z_base);

/// Mean and sample standard deviation (n - 1; 0 for one value) of a set of values.
struct MeanStd {
  double mean = 0, std = 0;
  int n = 0;
};
MeanStd mean_std(const std::vector<double>& v);

}  // namespace pipelines

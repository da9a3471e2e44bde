#pragma once
/// \file Closed outlines (polygons) and their plane geometry: area, perimeter, centroid,
/// arc-length resampling, smoothing, hull, bounding rectangle, Feret diameters, inscribed
/// circle, and the sub-pixel iso-contour (marching squares) that segmentation traces.

#include <Eigen/Core>
#include <vector>

namespace shape {

/// A closed outline: P  #P by 2 vertices (x, y), the last joined back to the first. Units are
/// those of the caller (pixels in image coordinates, or metres); any orientation.
using Outline = Eigen::Matrix<double, Eigen::Dynamic, 2>;

/// Signed shoelace area [unit^2]: positive when the vertices run counter-clockwise in a frame
/// whose y axis points up (so negative for a counter-clockwise-on-screen image outline).
double signed_area(const Outline& p);
/// |signed_area| [unit^2].
double area(const Outline& p);
/// Length of the closed polygon [unit].
double perimeter(const Outline& p);
/// Area centroid of the polygon [unit]. \pre area(p) > 0.
Eigen::Vector2d centroid(const Outline& p);
/// The same polygon with vertices in the order that makes signed_area() > 0.
Outline counter_clockwise(const Outline& p);

/// n points equally spaced in arc length along the closed polygon, starting at vertex 0, in
/// the polygon's direction (linear interpolation between vertices).
/// \throws std::invalid_argument if n < 3 or the polygon has zero length.
Outline resample_arc_length(const Outline& p, int n);

/// Gaussian smoothing along the arc: resampled at about `spacing` and convolved (circularly)
/// with a Gaussian of standard deviation `sigma` (both in the outline's unit). sigma <= 0
/// returns p. Shrinks a curve of radius R by about sigma^2 / (2 R).
Outline smooth_gaussian(const Outline& p, double sigma, double spacing = 0.5);

/// Convex hull, counter-clockwise in a y-up frame.
Outline convex_hull(const Outline& p);

/// Minimum-area enclosing rectangle (rotating calipers over the hull).
struct BoundingRect {
  double length = 0;     ///< long side [unit]
  double width = 0;      ///< short side [unit]
  double angle_rad = 0;  ///< direction of the long side from +x [rad], in (-pi/2, pi/2]
};
BoundingRect min_area_rect(const Outline& p);

/// Caliper (Feret) diameters by rotating calipers over the convex hull [unit]. The minimum
/// width is reached with one caliper flush with a hull edge (Toussaint 1983), so every edge
/// direction is tried. Both `min` and `max` are continuous in the outline: a rotation or a
/// small change of the outline moves them a little, never by a jump (unlike the sides of the
/// minimum-area rectangle, whose orientation can flip between two near-equal fits).
struct Feret {
  double max = 0;            ///< largest distance between two vertices (Feret length) [unit]
  double min = 0;            ///< smallest width between two parallel support lines [unit]
  double min_angle_rad = 0;  ///< direction of the calipers giving `min`, from +x [rad]
  /// Extent of the outline along the calipers giving `min`, i.e. orthogonal to the minimum
  /// width: with `min`, the sides of the minimum-width box [unit].
  double orthogonal = 0;
};
Feret feret_diameters(const Outline& p);

/// Radius of the largest circle inside the polygon [unit], from a Euclidean distance
/// transform of the polygon rasterised with about `resolution` pixels across its largest
/// extent (error about extent / resolution).
double inscribed_radius(const Outline& p, int resolution = 512);

/// Iso-contours of a sampled field at `level` by marching squares (Lorensen & Cline 1987 in
/// 2D): values  #h*#w row-major samples at integer (x, y) [px]; "inside" is value > level.
/// Saddle cells are resolved by the cell-centre mean. Returns every closed loop, in pixel
/// coordinates; loops touching the grid edge are closed along it (pad the grid to avoid).
std::vector<Outline> iso_contours(const std::vector<float>& values, int width, int height,
                                  double level);

/// The iso-contour loop with the largest enclosed area (empty Outline if none).
Outline largest_iso_contour(const std::vector<float>& values, int width, int height, double level);

}  // namespace shape

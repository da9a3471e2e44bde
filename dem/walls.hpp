#pragma once
/// \file Analytic walls: planes (fixed, or moving platens with a prescribed velocity) and the
/// inner surface of a finite cylinder (the drum). Pure geometry: overlap and normal of a sphere.

#include <string>

#include "dem/vec3.hpp"

namespace dem {

enum class WallKind { kPlane, kCylinder };

/// One wall. Spheres contact it from the side its normal points to (plane) or from inside
/// (cylinder). A plane with disk_radius > 0 is a finite disk (a platen) centred on `point`.
struct Wall {
  std::string name;
  WallKind kind = WallKind::kPlane;
  int material = 0;     ///< index into the MaterialTable
  Vec3 point;           ///< plane: a point on it / disk centre; cylinder: axis point at z0 [m]
  Vec3 normal{0, 0, 1}; ///< plane: unit normal into the domain; cylinder: unit axis [-]
  double radius = 0.0;  ///< cylinder inner radius [m]; plane: disk radius (0 = infinite) [m]
  double length = 0.0;  ///< cylinder length along the axis from `point` (0 = infinite) [m]
  Vec3 velocity;        ///< prescribed translation velocity [m/s] (platens)
};

/// \throws std::invalid_argument naming the wall, the field and its value.
void validate(const Wall& w);

/// Overlap of a sphere with a wall and the unit normal from the wall towards the sphere.
struct WallGap {
  double overlap;  ///< > 0 when in contact [m]
  Vec3 normal;     ///< from the wall to the sphere centre [-]
};

/// Gap of a sphere (centre c [m], radius r [m]) to wall w; overlap <= 0 means no contact.
inline WallGap wall_gap(const Wall& w, const Vec3& c, double r) {
  if (w.kind == WallKind::kPlane) {
    const Vec3 d = c - w.point;
    const double h = dot(d, w.normal);
    if (w.radius > 0.0) {
      const Vec3 lateral = d - h * w.normal;
      if (norm2(lateral) > w.radius * w.radius) return {-1.0, w.normal};
    }
    // Only the front side counts: a sphere whose centre went behind the plane is not pulled back.
    if (h < 0.0) return {-1.0, w.normal};
    return {r - h, w.normal};
  }
  const Vec3 d = c - w.point;
  const double along = dot(d, w.normal);
  if (w.length > 0.0 && (along < 0.0 || along > w.length)) return {-1.0, w.normal};
  const Vec3 radial = d - along * w.normal;
  const double rho = norm(radial);
  if (rho <= 0.0) return {-1.0, w.normal};
  const Vec3 inward = (-1.0 / rho) * radial;  // from the wall towards the axis
  return {r - (w.radius - rho), inward};
}

}  // namespace dem

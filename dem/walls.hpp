#pragma once
/// \file Analytic walls: planes (fixed, moving platens with a prescribed velocity, or servo
/// platens under force control) and finite cylinders acting on their inner side (a drum) or
/// their outer side (a post). Pure geometry: overlap and normal of a sphere.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

enum class WallKind { kPlane, kCylinder };

/// The face of a cylinder wall that acts: spheres inside it (a drum) or outside it (a post).
enum class CylinderSide { kInner, kOuter };

/// Force control of a plane wall (a servo platen), the gain form of PFC's and LIGGGHTS'
/// servo walls: each step the wall's speed along its normal is set to
///   v = relaxation (F_target - F) / (k_sum dt + c_sum),  clamped to [-max_speed, max_speed],
/// with F = -F_w . n the compressive force the particles exert on it, k_sum and c_sum the
/// sums of the normal stiffnesses and damping coefficients of its current contacts
/// (contact_model.hpp): a step at speed v changes F by about (k_sum dt + c_sum) v, so a
/// quasi-static bed closes the fraction `relaxation` of the force error per step. (PFC's
/// gain has k_sum dt alone; with contact damping the load also answers the wall's own speed,
/// and without c_sum the wall chatters.) With no contact the wall advances at max_speed. A
/// positive v moves the wall along its normal, into the domain.
struct ServoControl {
  bool enabled = false;
  double target_force = 0.0;  ///< F_target [N], >= 0
  double max_speed = 0.0;     ///< [m/s], > 0
  double relaxation = 0.5;    ///< alpha [-], in (0, 1]
};

/// One segment of a wall's velocity program: the velocity held while time < until.
struct VelocitySegment {
  double until = 0.0;  ///< end of the segment [s] (run time)
  Vec3 velocity;       ///< [m/s]
};

/// One wall. An infinite plane (radius 0) acts on spheres on the side its normal points to; a
/// cylinder on its chosen side. A plane with radius > 0 is a finite solid disc (a platen, an
/// indenter) centred on `point`: a plate of `thickness` behind its face, which acts on a sphere
/// with its face, its back and its rim (a thin disc, thickness 0, with both faces and its
/// edge). A wall moves by translation only, with its `velocity`.
struct Wall {
  std::string name;
  WallKind kind = WallKind::kPlane;
  int material = 0;      ///< index into the MaterialTable
  Vec3 point;            ///< plane: a point on it / disk centre; cylinder: axis point at z0 [m]
  Vec3 normal{0, 0, 1};  ///< plane: unit normal into the domain; cylinder: unit axis [-]
  double radius = 0.0;   ///< cylinder radius [m]; plane: disk radius (0 = infinite) [m]
  double length = 0.0;   ///< cylinder length along the axis from `point` (0 = infinite) [m]
  /// finite disc (plane with radius > 0): extent of the solid behind the face, along
  /// -normal [m]; an indenter rod reaching above the bed has thickness > the bed's height
  double thickness = 0.0;
  CylinderSide side = CylinderSide::kInner;  ///< cylinder: the face that acts
  Vec3 velocity;  ///< prescribed translation velocity [m/s] (platens, lifted cylinders)
  /// Mass of the wall [kg]; 0 = infinite. Contact damping uses the effective mass
  /// m M / (m + M) of the body m and the wall M (with 0: the body mass alone).
  double mass = 0.0;
  ServoControl servo;  ///< plane walls only: velocity set each step from the force error
  /// Velocity program (e.g. a cylinder lifted, held, lowered): when not empty, each step
  /// takes the velocity of the first segment whose `until` is later than the step's start
  /// time, and zero after the last one (the wall stops). Replaces `velocity`.
  std::vector<VelocitySegment> program;
};

/// \throws std::invalid_argument naming the wall, the field and its value.
void validate(const Wall& w);

/// Overlap of a sphere with a wall and the unit normal from the wall towards the sphere.
struct WallGap {
  double overlap;  ///< > 0 when in contact [m]
  Vec3 normal;     ///< from the wall to the sphere centre [-]
};

/// Gap of a sphere (centre c [m], radius r [m]) to a finite solid disc: radius w.radius, face
/// through w.point with outward normal w.normal, solid from the face back to w.thickness
/// behind it. Outside the solid the overlap is r minus the distance to its nearest point
/// (on a face, the rim edge or the side) and the normal points from that point to the centre;
/// a centre inside the solid is pushed out through the nearest surface.
inline WallGap disc_gap(const Wall& w, const Vec3& c, double r) {
  const Vec3 d = c - w.point;
  const double h = dot(d, w.normal);  // height over the face, > 0 in front of it
  const Vec3 lateral = d - h * w.normal;
  const double rho = norm(lateral);
  const double R = w.radius, T = w.thickness;
  const Vec3 out = rho > 0.0 ? (1.0 / rho) * lateral : Vec3{};  // radial, away from the axis
  const bool inside = rho < R && h < 0.0 && h > -T;
  if (!inside) {
    const double hc = std::min(0.0, std::max(-T, h));  // nearest point: height ...
    const double excess = std::max(0.0, rho - R);      // ... and how far outside the rim
    if (excess == 0.0) {                               // over a face: the plane's gap, exactly
      if (h >= 0.0) return {r - h, w.normal};
      if (h <= -T) return {r - (-T - h), -1.0 * w.normal};
      return {r, out};  // the centre on the side surface (rho = R)
    }
    const double dist = std::sqrt((h - hc) * (h - hc) + excess * excess);
    return {r - dist, (1.0 / dist) * ((h - hc) * w.normal + excess * out)};
  }
  const double to_face = -h, to_back = h + T, to_rim = R - rho;
  if (to_rim < to_face && to_rim < to_back && rho > 0.0) return {r + to_rim, out};
  if (to_back < to_face) return {r + to_back, -1.0 * w.normal};
  return {r + to_face, w.normal};
}

/// Gap of a sphere (centre c [m], radius r [m]) to wall w; overlap <= 0 means no contact.
inline WallGap wall_gap(const Wall& w, const Vec3& c, double r) {
  if (w.kind == WallKind::kPlane) {
    if (w.radius > 0.0) return disc_gap(w, c, r);
    const double h = dot(c - w.point, w.normal);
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
  // As for planes, only the acting face counts: a sphere whose centre is on the other side
  // of the surface (behind it) is never pulled through.
  if (w.side == CylinderSide::kOuter) {
    if (rho < w.radius) return {-1.0, w.normal};
    return {r - (rho - w.radius), (1.0 / rho) * radial};  // from the axis outwards
  }
  if (rho > w.radius) return {-1.0, w.normal};
  const Vec3 inward = (-1.0 / rho) * radial;  // from the wall towards the axis
  return {r - (w.radius - rho), inward};
}

}  // namespace dem

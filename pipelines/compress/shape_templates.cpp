#include "pipelines/compress/shape_templates.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pipelines {
namespace {

constexpr std::array<std::string_view, kShapeClasses> kNames = {"ellipsoid", "cone", "sheet",
                                                                "prism", "cylinder"};

/// Class profile in the mid-plane: the half-thickness t (along z) at (x, y) and the half-width
/// w (along y) at x, for half-dimensions a >= b >= c. Outside the outline t <= 0.
struct Profile {
  double t, w;
};

Profile profile(ShapeClass k, double x, double y, double a, double b, double c) {
  const double u = x / a;
  switch (k) {
    case ShapeClass::kEllipsoid: {
      const double w = b * std::sqrt(std::max(0.0, 1.0 - u * u));
      const double q = 1.0 - u * u - (y / b) * (y / b);
      return {c * std::sqrt(std::max(0.0, q)), w};
    }
    case ShapeClass::kCone: {  // base at x = -a, apex at x = +a, elliptic section b x c
      const double s = 0.5 * (1.0 - u);
      const double bw = b * s, ct = c * s;
      const double q = bw > 0 ? 1.0 - (y / bw) * (y / bw) : 0.0;
      return {ct * std::sqrt(std::max(0.0, q)), bw};
    }
    case ShapeClass::kSheet:  // flat plate with rounded corners
    case ShapeClass::kPrism:  // rectangular block
      return {c, b};
    case ShapeClass::kCylinder: {  // axis along x, elliptic section b x c
      const double q = 1.0 - (y / b) * (y / b);
      return {c * std::sqrt(std::max(0.0, q)), b};
    }
  }
  return {0, 0};
}

}  // namespace

std::string_view shape_name(ShapeClass c) { return kNames[static_cast<int>(c)]; }

ShapeClass shape_from_name(std::string_view name) {
  for (int k = 0; k < kShapeClasses; ++k)
    if (kNames[k] == name) return static_cast<ShapeClass>(k);
  throw std::invalid_argument("unknown shape class '" + std::string(name) +
                              "'; expected ellipsoid, cone, sheet, prism or cylinder");
}

dem::BodyTemplate make_shape_template(ShapeClass k, double L, double I, double S,
                                      const TemplateResolution& res) {
  if (!(S > 0.0 && I >= S && L >= I))
    throw std::invalid_argument(
        "shape '" + std::string(shape_name(k)) + "': dimensions L = " + std::to_string(L) +
        ", I = " + std::to_string(I) + ", S = " + std::to_string(S) + " m; need L >= I >= S > 0");
  if (res.spheres_along < 1 || res.max_rows < 1 || !(res.max_spacing > 0.0) ||
      !(res.min_radius_fraction > 0.0 && res.min_radius_fraction <= 1.0))
    throw std::invalid_argument(
        "template resolution: spheres_along and max_rows must be >= 1, "
        "max_spacing > 0, min_radius_fraction in (0, 1]");
  const double a = 0.5 * L, b = 0.5 * I, c = 0.5 * S;
  const double r_min = res.min_radius_fraction * c;
  // Rows across I: one when the section is about round (its radius then sqrt(t w) keeps the
  // section's area), more for flat particles (radius t, rows spread over the width).
  const int ny = std::clamp(static_cast<int>(std::lround(b / c)), 1, res.max_rows);
  const Profile mid = profile(k, 0.0, 0.0, a, b, c);
  const double r_mid = ny == 1 ? std::sqrt(mid.t * mid.w) : mid.t;
  const int nx =
      std::max(res.spheres_along,
               static_cast<int>(std::ceil((L - 2.0 * r_mid) / (res.max_spacing * r_mid))) + 1);
  dem::BodyTemplate t;
  t.name = std::string(shape_name(k));
  for (int i = 0; i < nx; ++i) {
    const double x = -a + (i + 0.5) * (2.0 * a / nx);
    const Profile p = profile(k, x, 0.0, a, b, c);
    double r = ny == 1 ? std::sqrt(p.t * p.w) : p.t;
    r = std::max(std::min(r, a), r_min);
    const double y_max = std::max(0.0, p.w - r);
    for (int j = 0; j < ny; ++j) {
      const double y = ny == 1 ? 0.0 : -y_max + j * (2.0 * y_max / (ny - 1));
      t.centers.push_back({x, y, 0.0});
      t.radii.push_back(r);
    }
  }
  // Move the centres along x (not the radii) so the end spheres touch x = +-L/2.
  double ex = 0, rx = 0, cx = 0;
  for (std::size_t s = 0; s < t.radii.size(); ++s)
    if (std::abs(t.centers[s].x) + t.radii[s] > ex) {
      ex = std::abs(t.centers[s].x) + t.radii[s];
      rx = t.radii[s];
      cx = std::abs(t.centers[s].x);
    }
  const double fx = cx > 0 ? std::max(0.0, a - rx) / cx : 1.0;
  for (dem::Vec3& p : t.centers) p.x *= fx;
  return t;
}

dem::BodyTemplate scaled_template(const dem::BodyTemplate& t, double s) {
  if (!(s > 0.0)) throw std::invalid_argument("template scale must be > 0");
  dem::BodyTemplate o = t;
  for (dem::Vec3& c : o.centers) c *= s;
  for (double& r : o.radii) r *= s;
  if (o.has_mass_properties) {
    o.mass.volume *= s * s * s;
    o.mass.mass *= s * s * s;
    o.mass.center_of_mass *= s;
    for (double& v : o.mass.inertia) v *= s * s * s * s * s;
  }
  return o;
}

dem::Vec3 template_half_extents(const dem::BodyTemplate& t) {
  dem::Vec3 e;
  for (std::size_t s = 0; s < t.radii.size(); ++s) {
    e.x = std::max(e.x, std::abs(t.centers[s].x) + t.radii[s]);
    e.y = std::max(e.y, std::abs(t.centers[s].y) + t.radii[s]);
    e.z = std::max(e.z, std::abs(t.centers[s].z) + t.radii[s]);
  }
  return e;
}

double template_bounding_radius(const dem::BodyTemplate& t) {
  double r = 0;
  for (std::size_t s = 0; s < t.radii.size(); ++s)
    r = std::max(r, dem::norm(t.centers[s]) + t.radii[s]);
  return r;
}

}  // namespace pipelines

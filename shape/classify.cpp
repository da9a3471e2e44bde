#include "shape/classify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace shape {

namespace {

double ramp(double x, double a, double b) { return std::clamp((x - a) / (b - a), 0.0, 1.0); }

struct Outline3 {
  double tri, oval, box;
};
Outline3 outline_membership(double rho) {
  const double tri = 1 - ramp(rho, 0.62, 0.70);
  const double box = ramp(rho, 0.82, 0.88);
  return {tri, std::max(0.0, 1 - tri - box), box};
}

Outline3 fourier_membership(double triangularity, double squareness) {
  const double tri = ramp(triangularity, 0.08, 0.16);
  const double box = ramp(squareness, 0.012, 0.03) * (1 - tri);
  return {tri, std::max(0.0, 1 - tri - box), box};
}

}  // namespace

Classification classify(const ClassifierInput& in) {
  if (!std::isfinite(in.elongation) || !std::isfinite(in.rectangularity))
    throw std::invalid_argument("classify: elongation and rectangularity must be finite");
  const bool has_s = std::isfinite(in.flatness);
  const bool has_side = std::isfinite(in.side_rectangularity);
  const bool has_fourier = std::isfinite(in.triangularity) || std::isfinite(in.squareness);
  if (has_fourier && !(std::isfinite(in.triangularity) && std::isfinite(in.squareness)))
    throw std::invalid_argument("classify: triangularity and squareness go together");
  Outline3 m = outline_membership(in.rectangularity);
  if (has_fourier) {
    const Outline3 f = fourier_membership(in.triangularity, in.squareness);
    constexpr double w = 1.0 / 3;
    m = {(1 - w) * m.tri + w * f.tri, (1 - w) * m.oval + w * f.oval, (1 - w) * m.box + w * f.box};
  }
  if (has_side) {
    const Outline3 s = outline_membership(in.side_rectangularity);
    m = {0.5 * (m.tri + s.tri), 0.5 * (m.oval + s.oval), 0.5 * (m.box + s.box)};
  }
  const double slender = 1 - ramp(in.elongation, 0.45, 0.60);
  const double sheet = has_s ? 1 - ramp(in.flatness, 0.45, 0.60) : 0.0;
  Classification c;
  auto& sc = c.scores;
  sc[static_cast<int>(ShapeClass::kCone)] = m.tri * (1 - sheet);
  sc[static_cast<int>(ShapeClass::kEllipsoid)] = m.oval * (1 - sheet);
  sc[static_cast<int>(ShapeClass::kPrism)] = m.box * (1 - slender) * (1 - sheet);
  sc[static_cast<int>(ShapeClass::kCylinder)] = m.box * slender * (1 - sheet);
  sc[static_cast<int>(ShapeClass::kSheet)] = sheet;
  int best = 0;
  for (int i = 1; i < kNumShapeClasses; ++i)
    if (sc[i] > sc[best]) best = i;
  double sum = 0;
  for (double v : sc) sum += v;
  c.shape = static_cast<ShapeClass>(best);
  c.confidence = sum > 0 ? sc[best] / sum : 0;
  for (int i = 0; i < kNumShapeClasses; ++i)
    if (i != best && sc[i] >= 0.5 * sc[best] && sc[i] > 0)
      c.cannot_tell_apart.push_back(static_cast<ShapeClass>(i));
  if (!has_s) c.cannot_tell_apart.push_back(ShapeClass::kSheet);
  char buf[240];
  std::snprintf(
      buf, sizeof buf, "rectangularity %.2f%s, elongation %.2f, flatness %s", in.rectangularity,
      has_side ? " (with side view)" : "", in.elongation,
      has_s ? std::to_string(in.flatness).substr(0, 4).c_str() : "unknown (plan view only)");
  c.reason = buf;
  if (has_fourier) {
    std::snprintf(buf, sizeof buf, ", triangularity %.3f, squareness %.3f", in.triangularity,
                  in.squareness);
    c.reason += buf;
  }
  return c;
}

}  // namespace shape

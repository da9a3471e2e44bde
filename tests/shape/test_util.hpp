#pragma once
// Analytic outlines shared by the shape tests.
#include <cmath>
#include <numbers>

#include "shape/contour.hpp"

namespace shape::test {

inline Outline ellipse_outline(double a, double b, int n = 720, double cx = 0, double cy = 0) {
  Outline o(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    o.row(i) << cx + a * std::cos(t), cy + b * std::sin(t);
  }
  return o;
}

// Regular polygon with k vertices on a circle of radius r.
inline Outline regular_polygon(int k, double r, double phase = 0) {
  Outline o(k, 2);
  for (int i = 0; i < k; ++i) {
    const double t = phase + 2 * std::numbers::pi * i / k;
    o.row(i) << r * std::cos(t), r * std::sin(t);
  }
  return o;
}

inline Outline rotate_scale_shift(const Outline& p, double ang, double s, double dx, double dy) {
  Outline o(p.rows(), 2);
  const double c = std::cos(ang), sn = std::sin(ang);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    o.row(i) << s * (c * p(i, 0) - sn * p(i, 1)) + dx, s * (sn * p(i, 0) + c * p(i, 1)) + dy;
  return o;
}

// The same closed polygon started at vertex k.
inline Outline restart(const Outline& p, int k) {
  Outline o(p.rows(), 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i) o.row(i) = p.row((i + k) % p.rows());
  return o;
}

}  // namespace shape::test

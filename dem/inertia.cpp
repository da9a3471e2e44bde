#include "dem/inertia.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace dem {

Eigen3x3 symmetric_eigen(const Mat3& in) {
  double a[3][3];
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[r][c] = 0.5 * (in[r * 3 + c] + in[c * 3 + r]);
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1.0 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // A <- A J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // A <- J^T A
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {  // V <- V J
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int x, int y) { return a[x][x] < a[y][y]; });
  double r[3][3];
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) r[k][c] = v[k][order[c]];
  // Right-handed: third column = first x second.
  const Vec3 c0{r[0][0], r[1][0], r[2][0]}, c1{r[0][1], r[1][1], r[2][1]};
  const Vec3 c2 = cross(c0, c1);
  r[0][2] = c2.x;
  r[1][2] = c2.y;
  r[2][2] = c2.z;
  // Rotation matrix -> quaternion (Shepperd).
  Quat q;
  const double tr = r[0][0] + r[1][1] + r[2][2];
  if (tr > 0) {
    const double s = 2.0 * std::sqrt(tr + 1.0);
    q = {0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s};
  } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]);
    q = {(r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s};
  } else if (r[1][1] > r[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]);
    q = {(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]);
    q = {(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s};
  }
  return {{a[order[0]][order[0]], a[order[1]][order[1]], a[order[2]][order[2]]}, normalized(q)};
}

namespace {

void check_spheres(const std::vector<Vec3>& centers, const std::vector<double>& radii,
                   double density) {
  if (centers.empty()) throw std::invalid_argument("mass properties: no spheres");
  if (centers.size() != radii.size())
    throw std::invalid_argument("mass properties: centres and radii differ in count");
  for (std::size_t k = 0; k < radii.size(); ++k)
    if (!(radii[k] > 0.0))
      throw std::invalid_argument("mass properties: sphere " + std::to_string(k) + " has radius " +
                                  std::to_string(radii[k]) + " m; must be > 0");
  if (!(density > 0.0))
    throw std::invalid_argument("mass properties: density " + std::to_string(density) +
                                " kg/m^3; must be > 0");
}

/// Raw moments of the union about the origin, on an n x n column grid.
struct Moments {
  double m0 = 0, mx = 0, my = 0, mz = 0;
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

Moments column_moments(const std::vector<Vec3>& c, const std::vector<double>& r, int n) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t k = 0; k < c.size(); ++k) {
    x0 = std::min(x0, c[k].x - r[k]);
    x1 = std::max(x1, c[k].x + r[k]);
    y0 = std::min(y0, c[k].y - r[k]);
    y1 = std::max(y1, c[k].y + r[k]);
  }
  const double hx = (x1 - x0) / n, hy = (y1 - y0) / n, da = hx * hy;
  Moments m;
  std::vector<std::pair<double, double>> iv;
  iv.reserve(c.size());
  for (int a = 0; a < n; ++a) {
    const double x = x0 + (a + 0.5) * hx;
    for (int b = 0; b < n; ++b) {
      const double y = y0 + (b + 0.5) * hy;
      iv.clear();
      for (std::size_t k = 0; k < c.size(); ++k) {
        const double h2 = r[k] * r[k] - (x - c[k].x) * (x - c[k].x) - (y - c[k].y) * (y - c[k].y);
        if (h2 <= 0.0) continue;
        const double h = std::sqrt(h2);
        iv.emplace_back(c[k].z - h, c[k].z + h);
      }
      if (iv.empty()) continue;
      std::sort(iv.begin(), iv.end());
      double s0 = 0, s1 = 0, s2 = 0;  // integrals of 1, z, z^2 over the union of intervals
      double lo = iv[0].first, hi = iv[0].second;
      auto flush = [&] {
        s0 += hi - lo;
        s1 += 0.5 * (hi * hi - lo * lo);
        s2 += (hi * hi * hi - lo * lo * lo) / 3.0;
      };
      for (std::size_t k = 1; k < iv.size(); ++k) {
        if (iv[k].first > hi) {
          flush();
          lo = iv[k].first;
          hi = iv[k].second;
        } else {
          hi = std::max(hi, iv[k].second);
        }
      }
      flush();
      m.m0 += s0 * da;
      m.mx += x * s0 * da;
      m.my += y * s0 * da;
      m.mz += s1 * da;
      m.xx += x * x * s0 * da;
      m.yy += y * y * s0 * da;
      m.zz += s2 * da;
      m.xy += x * y * s0 * da;
      m.xz += x * s1 * da;
      m.yz += y * s1 * da;
    }
  }
  return m;
}

MassProperties from_moments(const Moments& m, double density) {
  MassProperties p;
  p.volume = m.m0;
  p.mass = density * m.m0;
  const Vec3 g{m.mx / m.m0, m.my / m.m0, m.mz / m.m0};
  p.center_of_mass = g;
  // Second moments about the centre of mass.
  const double cxx = m.xx / m.m0 - g.x * g.x, cyy = m.yy / m.m0 - g.y * g.y,
               czz = m.zz / m.m0 - g.z * g.z;
  const double cxy = m.xy / m.m0 - g.x * g.y, cxz = m.xz / m.m0 - g.x * g.z,
               cyz = m.yz / m.m0 - g.y * g.z;
  const double M = p.mass;
  p.inertia = {M * (cyy + czz), -M * cxy, -M * cxz, -M * cxy,       M * (cxx + czz),
               -M * cyz,        -M * cxz, -M * cyz, M * (cxx + cyy)};
  return p;
}

}  // namespace

MassProperties sphere_union_mass_properties(const std::vector<Vec3>& centers,
                                            const std::vector<double>& radii, double density,
                                            double rel_tol) {
  check_spheres(centers, radii, density);
  if (centers.size() == 1) {
    MassProperties p;
    const double r = radii[0];
    p.volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.mass = density * p.volume;
    p.center_of_mass = centers[0];
    const double i = 0.4 * p.mass * r * r;
    p.inertia = {i, 0, 0, 0, i, 0, 0, 0, i};
    return p;
  }
  // Refine the column grid until two successive grids agree to rel_tol.
  MassProperties prev = from_moments(column_moments(centers, radii, 64), density);
  for (int n = 128; n <= 4096; n *= 2) {
    const MassProperties fine = from_moments(column_moments(centers, radii, n), density);
    const double dv = std::abs(fine.volume - prev.volume) / fine.volume;
    const double tr = fine.inertia[0] + fine.inertia[4] + fine.inertia[8];
    double di = 0;
    for (int k = 0; k < 9; ++k) di = std::max(di, std::abs(fine.inertia[k] - prev.inertia[k]));
    if (dv < rel_tol && di / tr < rel_tol) return fine;
    prev = fine;
  }
  throw std::runtime_error("mass properties of the sphere union did not converge to " +
                           std::to_string(rel_tol));
}

MassProperties sphere_sum_mass_properties(const std::vector<Vec3>& centers,
                                          const std::vector<double>& radii, double density) {
  check_spheres(centers, radii, density);
  MassProperties p;
  Vec3 g;
  for (std::size_t k = 0; k < centers.size(); ++k) {
    const double v = 4.0 / 3.0 * std::numbers::pi * radii[k] * radii[k] * radii[k];
    p.volume += v;
    g += (density * v) * centers[k];
  }
  p.mass = density * p.volume;
  p.center_of_mass = (1.0 / p.mass) * g;
  p.inertia.fill(0.0);
  for (std::size_t k = 0; k < centers.size(); ++k) {
    const double m = density * 4.0 / 3.0 * std::numbers::pi * radii[k] * radii[k] * radii[k];
    const double i0 = 0.4 * m * radii[k] * radii[k];
    const Vec3 d = centers[k] - p.center_of_mass;
    const double d2 = norm2(d);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        p.inertia[a * 3 + b] += (a == b ? i0 + m * d2 : 0.0) - m * d[a] * d[b];
  }
  return p;
}

}  // namespace dem

#include "clump/parametric.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

namespace clump {
namespace {

constexpr double kPi = std::numbers::pi;

double signed_volume(const TriMesh& m) {
  double v = 0;
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const Eigen::Vector3d a = m.V.row(m.F(t, 0)).transpose(), b = m.V.row(m.F(t, 1)).transpose(),
                          c = m.V.row(m.F(t, 2)).transpose();
    v += a.dot(b.cross(c));
  }
  return v / 6;
}

// Loft of rings (u, v) stacked along w, closed by fans to tip0 / tip1 (given as (u, v, w)).
// stack_axis 2: (x, y, z) = (u, v, w); stack_axis 0: (x, y, z) = (w, u, v) (a cyclic
// permutation, so orientation is kept).
TriMesh loft_rings(const std::vector<Eigen::MatrixX2d>& rings, const std::vector<double>& w,
                   const Eigen::Vector3d& tip0, const Eigen::Vector3d& tip1, int stack_axis) {
  const int ns = static_cast<int>(rings.size());
  const int M = static_cast<int>(rings[0].rows());
  TriMesh m;
  m.V.resize(ns * M + 2, 3);
  auto put = [&](int row, double u, double v, double ww) {
    if (stack_axis == 2)
      m.V.row(row) << u, v, ww;
    else
      m.V.row(row) << ww, u, v;
  };
  for (int s = 0; s < ns; ++s)
    for (int i = 0; i < M; ++i) put(s * M + i, rings[s](i, 0), rings[s](i, 1), w[s]);
  put(ns * M, tip0.x(), tip0.y(), tip0.z());
  put(ns * M + 1, tip1.x(), tip1.y(), tip1.z());
  m.F.resize(2 * M * (ns - 1) + 2 * M, 3);
  int f = 0;
  for (int s = 0; s + 1 < ns; ++s)
    for (int i = 0; i < M; ++i) {
      const int a = s * M + i, b = s * M + (i + 1) % M, c = (s + 1) * M + (i + 1) % M,
                d = (s + 1) * M + i;
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  for (int i = 0; i < M; ++i) {
    m.F.row(f++) << ns * M, (i + 1) % M, i;
    m.F.row(f++) << ns * M + 1, (ns - 1) * M + i, (ns - 1) * M + (i + 1) % M;
  }
  if (signed_volume(m) < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

// A convex core cross-section: an ellipse (semi-axes a, b) or a convex CCW polygon, offset by
// a disk of radius q, sampled at M outward-normal angles (so rings of different sizes match).
struct Core {
  bool ellipse = true;
  double a = 0, b = 0;
  Eigen::MatrixX2d poly;
  Eigen::MatrixX2d ring(int M, double scale, double q) const {
    Eigen::MatrixX2d r(M, 2);
    for (int i = 0; i < M; ++i) {
      const double th = 2 * kPi * i / M;
      const Eigen::Vector2d n(std::cos(th), std::sin(th));
      Eigen::Vector2d p;
      if (ellipse) {
        const double A = scale * a, B = scale * b;
        const double den = std::sqrt(A * A * n.x() * n.x() + B * B * n.y() * n.y());
        p = den > 0 ? Eigen::Vector2d(A * A * n.x() / den, B * B * n.y() / den)
                    : Eigen::Vector2d::Zero();
      } else {
        Eigen::Index best = 0;
        (poly * n).maxCoeff(&best);
        p = scale * poly.row(best).transpose();
      }
      r.row(i) = (p + q * n).transpose();
    }
    return r;
  }
};

// Rounded solid along x: core(x) scaled by scale(x) between x = -l and +l, ends rounded with
// quarter circles of radius rho (Minkowski sum of the core with a ball, Core::ring).
TriMesh rounded_extrusion(const Core& core, double l, double rho, bool taper, int M) {
  std::vector<Eigen::MatrixX2d> rings;
  std::vector<double> xs;
  const int n_cap = std::max(4, M / 8);
  auto scale_at = [&](double x) { return taper ? std::clamp((l - x) / (2 * l), 0.0, 1.0) : 1.0; };
  // Start cap: x from -l - rho (excluded, the tip) to -l.
  for (int k = 1; k <= n_cap; ++k) {
    const double phi = 0.5 * kPi * k / n_cap;  // 0 at the tip
    const double x = -l - rho * std::cos(phi);
    rings.push_back(core.ring(M, scale_at(-l), rho * std::sin(phi)));
    xs.push_back(x);
  }
  const int n_body = taper ? std::max(2, M / 4) : 2;
  for (int k = 1; k < n_body; ++k) {
    const double x = -l + 2 * l * k / (n_body - 1);
    rings.push_back(core.ring(M, scale_at(x), rho));
    xs.push_back(x);
  }
  for (int k = n_cap - 1; k >= 1; --k) {
    const double phi = 0.5 * kPi * k / n_cap;
    rings.push_back(core.ring(M, scale_at(l), rho * std::sin(phi)));
    xs.push_back(l + rho * std::cos(phi));
  }
  // Tips: the centres of the end faces (the core's centroid, at the origin of (y, z)).
  return loft_rings(rings, xs, Eigen::Vector3d(0, 0, -l - rho), Eigen::Vector3d(0, 0, l + rho), 0);
}

}  // namespace

TriMesh make_icosphere(int subdivisions) {
  if (subdivisions < 0 || subdivisions > 8)
    throw std::invalid_argument("icosphere: subdivisions must be in [0, 8]");
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      mid[key] = static_cast<int>(v.size()) - 1;
      return static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  TriMesh m;
  m.V.resize(v.size(), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(i) = v[i].transpose();
  m.F.resize(f.size(), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.F.row(i) << f[i][0], f[i][1], f[i][2];
  if (signed_volume(m) < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

TriMesh make_parametric_mesh(ShapeClass cls, double L, double I, double S,
                             const ParametricOptions& o) {
  if (!(S > 0 && I >= S && L >= I && std::isfinite(L)))
    throw std::invalid_argument(
        "parametric " + to_string(cls) + ": dimensions L = " + std::to_string(L) +
        ", I = " + std::to_string(I) + ", S = " + std::to_string(S) + "; need L >= I >= S > 0");
  if (!(o.rounding > 0 && o.rounding <= 1))
    throw std::invalid_argument("parametric: rounding = " + std::to_string(o.rounding) +
                                "; must be in (0, 1]");
  if (o.prism_sides < 3) throw std::invalid_argument("parametric: prism_sides must be >= 3");
  if (o.n_around < 12) throw std::invalid_argument("parametric: n_around must be >= 12");
  if (cls == ShapeClass::kEllipsoid) {
    TriMesh m = make_icosphere(o.subdivisions);
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
      m.V(i, 0) *= L / 2;
      m.V(i, 1) *= I / 2;
      m.V(i, 2) *= S / 2;
    }
    return m;
  }
  const double rho = o.rounding * S / 2;
  const double l = L / 2 - rho, a = I / 2 - rho, b = S / 2 - rho;
  Core core;
  switch (cls) {
    case ShapeClass::kCylinder:
    case ShapeClass::kCone:
      core.a = a;
      core.b = b;
      return rounded_extrusion(core, l, rho, cls == ShapeClass::kCone, o.n_around);
    case ShapeClass::kSheet:
      core.ellipse = false;
      core.poly.resize(4, 2);
      core.poly << a, b, -a, b, -a, -b, a, -b;
      return rounded_extrusion(core, l, rho, false, o.n_around);
    case ShapeClass::kPrism: {
      // Regular n-gon, one vertex up (+z), then stretched to fill 2a x 2b.
      const int n = o.prism_sides;
      Eigen::MatrixX2d p(n, 2);
      for (int i = 0; i < n; ++i) {
        const double th = kPi / 2 + 2 * kPi * i / n;
        p.row(i) << std::cos(th), std::sin(th);
      }
      const Eigen::Vector2d lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
      for (int i = 0; i < n; ++i) {
        p(i, 0) = -a + 2 * a * (p(i, 0) - lo.x()) / (hi.x() - lo.x());
        p(i, 1) = -b + 2 * b * (p(i, 1) - lo.y()) / (hi.y() - lo.y());
      }
      core.ellipse = false;
      core.poly = p;
      TriMesh m = rounded_extrusion(core, l, rho, false, o.n_around);
      return m;
    }
    case ShapeClass::kEllipsoid:
      break;
  }
  return {};
}

Eigen::MatrixX2d resample_outline(const Eigen::MatrixX2d& outline, int n) {
  const int P = static_cast<int>(outline.rows());
  if (P < 3) throw std::invalid_argument("outline: needs at least 3 points");
  if (n < 3) throw std::invalid_argument("outline: resampling needs n >= 3");
  double area2 = 0;
  for (int i = 0; i < P; ++i) {
    const int j = (i + 1) % P;
    area2 += outline(i, 0) * outline(j, 1) - outline(j, 0) * outline(i, 1);
  }
  if (area2 == 0) throw std::invalid_argument("outline: zero area");
  Eigen::MatrixX2d q = outline;
  if (area2 < 0) q = outline.colwise().reverse().eval();
  const Eigen::RowVector2d c = q.colwise().mean();
  // Start where the ray from the centroid along +x crosses the outline (largest x crossing).
  int start = 0;
  double best_x = -std::numeric_limits<double>::infinity();
  double start_t = 0;
  for (int i = 0; i < P; ++i) {
    const int j = (i + 1) % P;
    const double y0 = q(i, 1) - c.y(), y1 = q(j, 1) - c.y();
    if ((y0 <= 0 && y1 > 0) || (y1 <= 0 && y0 > 0)) {
      const double t = y0 / (y0 - y1);
      const double x = q(i, 0) + t * (q(j, 0) - q(i, 0));
      if (x > best_x) best_x = x, start = i, start_t = t;
    }
  }
  std::vector<Eigen::Vector2d> pts;
  const Eigen::Vector2d s0 =
      (q.row(start) + start_t * (q.row((start + 1) % P) - q.row(start))).transpose();
  pts.push_back(s0);
  for (int k = 1; k <= P; ++k) pts.push_back(q.row((start + k) % P).transpose());
  pts.push_back(s0);
  std::vector<double> cum(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
  Eigen::MatrixX2d r(n, 2);
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = cum.back() * k / n;
    while (seg + 2 < cum.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? (s - cum[seg]) / len : 0;
    r.row(k) = (pts[seg] + t * (pts[seg + 1] - pts[seg])).transpose();
  }
  return r;
}

TriMesh loft_outlines(const std::vector<Eigen::MatrixX2d>& outlines,
                      const std::vector<double>& heights, int n_around) {
  if (outlines.size() < 2 || outlines.size() != heights.size())
    throw std::invalid_argument("loft: needs >= 2 outlines and one height per outline");
  for (std::size_t i = 1; i < heights.size(); ++i)
    if (!(heights[i] > heights[i - 1])) throw std::invalid_argument("loft: heights must increase");
  std::vector<Eigen::MatrixX2d> rings;
  for (const auto& o : outlines) rings.push_back(resample_outline(o, n_around));
  const Eigen::RowVector2d c0 = rings.front().colwise().mean(), c1 = rings.back().colwise().mean();
  return loft_rings(rings, heights, Eigen::Vector3d(c0.x(), c0.y(), heights.front()),
                    Eigen::Vector3d(c1.x(), c1.y(), heights.back()), 2);
}

namespace {
// Smallest and largest crossing of the line u = x with a closed outline (u, v); false if none.
bool crossing_interval(const Eigen::MatrixX2d& P, double x, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  const int n = static_cast<int>(P.rows());
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const double x0 = P(i, 0), x1 = P(j, 0);
    if ((x0 <= x && x1 > x) || (x1 <= x && x0 > x)) {
      const double v = P(i, 1) + (x - x0) / (x1 - x0) * (P(j, 1) - P(i, 1));
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return hi > lo;
}
}  // namespace

TriMesh loft_silhouettes(const Eigen::MatrixX2d& plan, const Eigen::MatrixX2d& side, int n_sections,
                         int n_around, double section_exponent) {
  if (!(section_exponent >= 1))
    throw std::invalid_argument("silhouettes: section exponent " +
                                std::to_string(section_exponent) + " must be >= 1");
  const double q = 2 / section_exponent;
  if (plan.rows() < 3 || side.rows() < 3)
    throw std::invalid_argument("silhouettes: need >= 3 points each");
  if (n_sections < 3 || n_around < 8)
    throw std::invalid_argument("silhouettes: too few sections or points");
  const double x0 = std::max(plan.col(0).minCoeff(), side.col(0).minCoeff());
  const double x1 = std::min(plan.col(0).maxCoeff(), side.col(0).maxCoeff());
  if (!(x1 > x0)) throw std::invalid_argument("silhouettes: plan and side x ranges do not overlap");
  std::vector<Eigen::MatrixX2d> rings;
  std::vector<double> xs;
  Eigen::Vector2d c_first = Eigen::Vector2d::Zero(), c_last = Eigen::Vector2d::Zero();
  for (int s = 0; s < n_sections; ++s) {
    const double t = 0.5 * (1 - std::cos(kPi * (s + 0.5) / n_sections));
    const double x = x0 + (x1 - x0) * t;
    double ylo, yhi, zlo, zhi;
    if (!crossing_interval(plan, x, ylo, yhi) || !crossing_interval(side, x, zlo, zhi)) continue;
    const double yc = 0.5 * (ylo + yhi), zc = 0.5 * (zlo + zhi), hy = 0.5 * (yhi - ylo),
                 hz = 0.5 * (zhi - zlo);
    Eigen::MatrixX2d r(n_around, 2);
    for (int i = 0; i < n_around; ++i) {
      const double th = 2 * kPi * i / n_around, c = std::cos(th), sn = std::sin(th);
      r.row(i) << yc + hy * std::copysign(std::pow(std::abs(c), q), c),
          zc + hz * std::copysign(std::pow(std::abs(sn), q), sn);
    }
    if (rings.empty()) c_first = {yc, zc};
    c_last = {yc, zc};
    rings.push_back(r);
    xs.push_back(x);
  }
  if (rings.size() < 2) throw std::invalid_argument("silhouettes: fewer than 2 usable sections");
  return loft_rings(rings, xs, Eigen::Vector3d(c_first.x(), c_first.y(), x0),
                    Eigen::Vector3d(c_last.x(), c_last.y(), x1), 0);
}

}  // namespace clump

#include "shape/contour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <unordered_map>

namespace shape {

double signed_area(const Outline& p) {
  const Eigen::Index n = p.rows();
  double s = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    s += p(i, 0) * p(j, 1) - p(j, 0) * p(i, 1);
  }
  return 0.5 * s;
}

double area(const Outline& p) { return std::abs(signed_area(p)); }

double perimeter(const Outline& p) {
  const Eigen::Index n = p.rows();
  double s = 0;
  for (Eigen::Index i = 0; i < n; ++i) s += (p.row((i + 1) % n) - p.row(i)).norm();
  return s;
}

Eigen::Vector2d centroid(const Outline& p) {
  const Eigen::Index n = p.rows();
  double a = 0, cx = 0, cy = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    const double c = p(i, 0) * p(j, 1) - p(j, 0) * p(i, 1);
    a += c;
    cx += (p(i, 0) + p(j, 0)) * c;
    cy += (p(i, 1) + p(j, 1)) * c;
  }
  return {cx / (3 * a), cy / (3 * a)};
}

Outline counter_clockwise(const Outline& p) {
  if (signed_area(p) >= 0) return p;
  return p.colwise().reverse();
}

Outline resample_arc_length(const Outline& p, int n) {
  if (n < 3) throw std::invalid_argument("resample_arc_length: n = " + std::to_string(n) + " < 3");
  const Eigen::Index m = p.rows();
  std::vector<double> cum(m + 1, 0.0);
  for (Eigen::Index i = 0; i < m; ++i) cum[i + 1] = cum[i] + (p.row((i + 1) % m) - p.row(i)).norm();
  const double total = cum[m];
  if (!(total > 0)) throw std::invalid_argument("resample_arc_length: outline has zero length");
  Outline out(n, 2);
  Eigen::Index seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = total * k / n;
    while (seg < m - 1 && cum[seg + 1] <= s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? (s - cum[seg]) / len : 0.0;
    out.row(k) = (1 - t) * p.row(seg) + t * p.row((seg + 1) % m);
  }
  return out;
}

Outline smooth_gaussian(const Outline& p, double sigma, double spacing) {
  if (sigma <= 0 || p.rows() < 3) return p;
  const int n = std::max(16, static_cast<int>(std::ceil(perimeter(p) / spacing)));
  const Outline q = resample_arc_length(p, n);
  const double h = perimeter(p) / n;
  const double s = sigma / h;  // in samples
  const int half = std::min(n / 2 - 1, static_cast<int>(std::ceil(3 * s)));
  std::vector<double> w(2 * half + 1);
  double sum = 0;
  for (int k = -half; k <= half; ++k) sum += w[k + half] = std::exp(-0.5 * k * k / (s * s));
  for (double& x : w) x /= sum;
  Outline out = Outline::Zero(n, 2);
  for (int i = 0; i < n; ++i)
    for (int k = -half; k <= half; ++k) out.row(i) += w[k + half] * q.row(((i + k) % n + n) % n);
  return out;
}

namespace {

// Hull in double precision (Andrew's monotone chain), counter-clockwise with y up.
Outline hull_double(const Outline& p) {
  std::vector<Eigen::Vector2d> pts(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) pts[i] = p.row(i).transpose();
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) {
    Outline o(pts.size(), 2);
    for (std::size_t i = 0; i < pts.size(); ++i) o.row(i) = pts[i].transpose();
    return o;
  }
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  Outline o(h.size(), 2);
  for (std::size_t i = 0; i < h.size(); ++i) o.row(i) = h[i].transpose();
  return o;
}

}  // namespace

Outline convex_hull(const Outline& p) { return hull_double(p); }

BoundingRect min_area_rect(const Outline& p) {
  const Outline h = hull_double(p);
  const Eigen::Index n = h.rows();
  BoundingRect best;
  double best_area = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Vector2d e = (h.row((i + 1) % n) - h.row(i)).transpose();
    const double len = e.norm();
    if (len <= 0) continue;
    e /= len;
    const Eigen::Vector2d nrm(-e.y(), e.x());
    double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Vector2d q = h.row(j).transpose();
      a0 = std::min(a0, q.dot(e));
      a1 = std::max(a1, q.dot(e));
      b0 = std::min(b0, q.dot(nrm));
      b1 = std::max(b1, q.dot(nrm));
    }
    const double da = a1 - a0, db = b1 - b0;
    if (da * db < best_area) {
      best_area = da * db;
      const Eigen::Vector2d dir = da >= db ? e : nrm;
      best.length = std::max(da, db);
      best.width = std::min(da, db);
      double ang = std::atan2(dir.y(), dir.x());
      if (ang <= -std::numbers::pi / 2) ang += std::numbers::pi;
      if (ang > std::numbers::pi / 2) ang -= std::numbers::pi;
      best.angle_rad = ang;
    }
  }
  return best;
}

Feret feret_diameters(const Outline& p) {
  const Outline h = hull_double(p);
  const Eigen::Index n = h.rows();
  Feret f;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) f.max = std::max(f.max, (h.row(i) - h.row(j)).norm());
  f.min = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Vector2d e = (h.row((i + 1) % n) - h.row(i)).transpose();
    if (e.norm() <= 0) continue;
    e.normalize();
    double w = 0, a0 = 0, a1 = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Vector2d d = (h.row(j) - h.row(i)).transpose();
      w = std::max(w, std::abs(d.x() * e.y() - d.y() * e.x()));
      a0 = std::min(a0, d.dot(e));
      a1 = std::max(a1, d.dot(e));
    }
    if (w < f.min) {
      f.min = w;
      f.orthogonal = a1 - a0;
      double ang = std::atan2(e.y(), e.x());
      if (ang <= -std::numbers::pi / 2) ang += std::numbers::pi;
      if (ang > std::numbers::pi / 2) ang -= std::numbers::pi;
      f.min_angle_rad = ang;
    }
  }
  if (!std::isfinite(f.min)) f.min = 0;
  return f;
}

double inscribed_radius(const Outline& p, int resolution) {
  const Eigen::Vector2d lo = p.colwise().minCoeff().transpose();
  const Eigen::Vector2d hi = p.colwise().maxCoeff().transpose();
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) return 0;
  const double scale = resolution / extent;
  const int pad = 3;
  const int w = static_cast<int>(std::ceil((hi.x() - lo.x()) * scale)) + 2 * pad + 1;
  const int hgt = static_cast<int>(std::ceil((hi.y() - lo.y()) * scale)) + 2 * pad + 1;
  cv::Mat mask = cv::Mat::zeros(hgt, w, CV_8U);
  constexpr int kShift = 8;  // sub-pixel vertices for fillPoly
  std::vector<cv::Point> poly(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    poly[i] = cv::Point(
        static_cast<int>(std::lround(((p(i, 0) - lo.x()) * scale + pad) * (1 << kShift))),
        static_cast<int>(std::lround(((p(i, 1) - lo.y()) * scale + pad) * (1 << kShift))));
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255), cv::LINE_8,
               kShift);
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double mx = 0;
  cv::minMaxLoc(dist, nullptr, &mx);
  // The transform measures to the nearest background pixel centre: half a pixel beyond the edge.
  return std::max(0.0, mx - 0.5) / scale;
}

std::vector<Outline> iso_contours(const std::vector<float>& values, int width, int height,
                                  double level) {
  // Pad with one ring below the level so that every loop closes; padded (i, j) = original
  // (i - 1, j - 1).
  const int w = width + 2, h = height + 2;
  const float low = static_cast<float>(level) - 1.0f;
  std::vector<float> v(static_cast<std::size_t>(w) * h, low);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      v[static_cast<std::size_t>(y + 1) * w + x + 1] =
          values[static_cast<std::size_t>(y) * width + x];
  auto at = [&](int x, int y) { return v[static_cast<std::size_t>(y) * w + x]; };
  auto in = [&](int x, int y) { return at(x, y) > level; };
  // Edge-point ids: horizontal edge (x,y)-(x+1,y) -> 2*(y*w+x); vertical (x,y)-(x,y+1) -> +1.
  auto hid = [&](int x, int y) { return 2L * (static_cast<long>(y) * w + x); };
  auto vid = [&](int x, int y) { return 2L * (static_cast<long>(y) * w + x) + 1; };
  std::unordered_map<long, std::array<long, 2>> nbr;
  std::unordered_map<long, Eigen::Vector2d> pos;
  auto point = [&](long id) -> void {
    if (pos.count(id)) return;
    const long cell = id / 2;
    const int x = static_cast<int>(cell % w), y = static_cast<int>(cell / w);
    const int x2 = (id & 1) ? x : x + 1, y2 = (id & 1) ? y + 1 : y;
    const double a = at(x, y), b = at(x2, y2);
    const double t = (level - a) / (b - a);
    pos[id] = Eigen::Vector2d(x + t * (x2 - x) - 1.0, y + t * (y2 - y) - 1.0);
  };
  auto link = [&](long a, long b) {
    point(a);
    point(b);
    for (auto [p, q] : {std::pair{a, b}, std::pair{b, a}}) {
      auto it = nbr.find(p);
      if (it == nbr.end())
        nbr[p] = {q, -1};
      else
        it->second[1] = q;
    }
  };
  for (int y = 0; y + 1 < h; ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      const bool b0 = in(x, y), b1 = in(x + 1, y), b2 = in(x + 1, y + 1), b3 = in(x, y + 1);
      const int c = b0 | (b1 << 1) | (b2 << 2) | (b3 << 3);
      if (c == 0 || c == 15) continue;
      const long e0 = hid(x, y), e1 = vid(x + 1, y), e2 = hid(x, y + 1), e3 = vid(x, y);
      std::vector<long> cut;
      if (b0 != b1) cut.push_back(e0);
      if (b1 != b2) cut.push_back(e1);
      if (b2 != b3) cut.push_back(e2);
      if (b3 != b0) cut.push_back(e3);
      if (cut.size() == 2) {
        link(cut[0], cut[1]);
      } else {  // saddle: b0 == b2 != b1 == b3
        const double centre = 0.25 * (at(x, y) + at(x + 1, y) + at(x + 1, y + 1) + at(x, y + 1));
        if ((centre > level) == b0) {  // b0 and b2 joined: cut off b1 and b3
          link(e0, e1);
          link(e2, e3);
        } else {  // cut off b0 and b2
          link(e3, e0);
          link(e1, e2);
        }
      }
    }
  }
  std::vector<Outline> loops;
  std::unordered_map<long, bool> seen;
  for (const auto& [start, unused] : nbr) {
    (void)unused;
    if (seen[start]) continue;
    std::vector<Eigen::Vector2d> pts;
    long prev = -1, cur = start;
    while (cur >= 0 && !seen[cur]) {
      seen[cur] = true;
      pts.push_back(pos[cur]);
      const auto& nb = nbr[cur];
      const long next = nb[0] != prev ? nb[0] : nb[1];
      prev = cur;
      cur = next;
    }
    if (pts.size() < 3) continue;
    Outline o(pts.size(), 2);
    for (std::size_t i = 0; i < pts.size(); ++i) o.row(i) = pts[i].transpose();
    loops.push_back(std::move(o));
  }
  return loops;
}

Outline largest_iso_contour(const std::vector<float>& values, int width, int height, double level) {
  std::vector<Outline> loops = iso_contours(values, width, height, level);
  Outline best;
  double best_area = 0;
  for (Outline& l : loops) {
    const double a = area(l);
    if (a > best_area) {
      best_area = a;
      best = std::move(l);
    }
  }
  return best;
}

}  // namespace shape

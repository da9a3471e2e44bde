#include "shape/indices.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace shape {

std::string to_string(Zingg z) {
  switch (z) {
    case Zingg::kEquant:
      return "equant";
    case Zingg::kDisc:
      return "disc";
    case Zingg::kRod:
      return "rod";
    case Zingg::kBlade:
      return "blade";
    default:
      return "unknown";
  }
}

Zingg zingg_class(double elongation, double flatness) {
  if (!std::isfinite(flatness) || !std::isfinite(elongation)) return Zingg::kUnknown;
  constexpr double k = 2.0 / 3.0;
  if (elongation > k) return flatness > k ? Zingg::kEquant : Zingg::kDisc;
  return flatness > k ? Zingg::kRod : Zingg::kBlade;
}

namespace {

// Outermost crossing of the ray from c in direction th (y-up frame of p).
double ray_radius(const Outline& p, const Eigen::Vector2d& c, double th) {
  const Eigen::Vector2d u(std::cos(th), std::sin(th));
  double best = 0;
  const Eigen::Index m = p.rows();
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Vector2d a = p.row(i).transpose() - c;
    const Eigen::Vector2d e = p.row((i + 1) % m).transpose() - c - a;
    const double den = u.x() * e.y() - u.y() * e.x();
    if (std::abs(den) < 1e-300) continue;
    const double s = (a.x() * u.y() - a.y() * u.x()) / den;
    if (s < 0 || s > 1) continue;
    best = std::max(best, (a.x() * e.y() - a.y() * e.x()) / den);
  }
  return best;
}

// Kasa (1976) algebraic circle fit; returns the radius (infinity for collinear points).
double kasa_radius(const std::vector<Eigen::Vector2d>& pts) {
  const int n = static_cast<int>(pts.size());
  if (n < 3) return std::numeric_limits<double>::infinity();
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : pts) mean += q;
  mean /= n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = pts[i] - mean;
    A(i, 0) = q.x();
    A(i, 1) = q.y();
    A(i, 2) = 1;
    b(i) = q.squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  const double r2 = s(2) + 0.25 * (s(0) * s(0) + s(1) * s(1));
  return r2 > 0 ? std::sqrt(r2) : std::numeric_limits<double>::infinity();
}

}  // namespace

std::pair<double, int> corner_roundness(const Outline& outline, double r_ins, int kSpan,
                                        double smooth) {
  if (!(r_ins > 0)) return {1.0, 0};
  constexpr int kN = 256;
  Outline p = outline;
  p.col(1) = -p.col(1);
  p = counter_clockwise(p);
  if (smooth > 0) p = smooth_gaussian(p, smooth * perimeter(p), perimeter(p) / 512);
  p = resample_arc_length(p, kN);
  std::vector<bool> corner(kN, false);
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector2d a = p.row((i - kSpan + kN) % kN).transpose();
    const Eigen::Vector2d b = p.row(i).transpose();
    const Eigen::Vector2d c = p.row((i + kSpan) % kN).transpose();
    const double cross = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
    if (cross <= 0) continue;  // concave or straight
    // Circumradius of the triangle abc: |ab| |bc| |ca| / (4 area).
    const double r = (b - a).norm() * (c - b).norm() * (a - c).norm() / (2 * std::abs(cross));
    corner[i] = r < r_ins;
  }
  int first_gap = -1;
  for (int i = 0; i < kN; ++i)
    if (!corner[i]) {
      first_gap = i;
      break;
    }
  if (first_gap < 0) return {1.0, 0};  // the whole outline is one curve tighter than r_ins
  std::vector<double> radii;
  for (int k = 0; k < kN;) {
    const int i = (first_gap + k) % kN;
    if (!corner[i]) {
      ++k;
      continue;
    }
    std::vector<Eigen::Vector2d> run;
    while (k < kN && corner[(first_gap + k) % kN]) {
      run.push_back(p.row((first_gap + k) % kN).transpose());
      ++k;
    }
    if (run.size() < 2) continue;  // single-sample spikes are noise
    radii.push_back(std::min(kasa_radius(run), r_ins));
  }
  if (radii.empty()) return {1.0, 0};
  double s = 0;
  for (double r : radii) s += r;
  return {s / radii.size() / r_ins, static_cast<int>(radii.size())};
}

double radius_angularity(const Outline& outline) {
  Outline p = outline;
  p.col(1) = -p.col(1);
  p = counter_clockwise(p);
  const double a = area(p);
  const Eigen::Vector2d c = centroid(p);
  // Central second moments of the polygon (Steger 1996 / standard polygon formulas).
  double mxx = 0, myy = 0, mxy = 0;
  const Eigen::Index m = p.rows();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double x0 = p(i, 0) - c.x(), y0 = p(i, 1) - c.y();
    const double x1 = p((i + 1) % m, 0) - c.x(), y1 = p((i + 1) % m, 1) - c.y();
    const double cr = x0 * y1 - x1 * y0;
    mxx += cr * (x0 * x0 + x0 * x1 + x1 * x1) / 12.0;
    myy += cr * (y0 * y0 + y0 * y1 + y1 * y1) / 12.0;
    mxy += cr * (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) / 24.0;
  }
  // mxx = integral of x^2 dA etc.; a solid ellipse of semi-axis a has variance a^2 / 4.
  Eigen::Matrix2d cov;
  cov << mxx / a, mxy / a, mxy / a, myy / a;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const double l_min = std::max(es.eigenvalues()(0), 1e-300),
               l_max = std::max(es.eigenvalues()(1), 1e-300);
  double sa = 2 * std::sqrt(l_max), sb = 2 * std::sqrt(l_min);
  const double k = std::sqrt(a / (std::numbers::pi * sa * sb));  // equal area
  sa *= k;
  sb *= k;
  const Eigen::Vector2d major = es.eigenvectors().col(1);
  const double orient = std::atan2(major.y(), major.x());
  double sum = 0;
  for (int j = 0; j < 72; ++j) {
    const double th = j * std::numbers::pi / 36.0;
    const double r = ray_radius(p, c, th);
    const double ph = th - orient;
    const double ree = sa * sb / std::hypot(sb * std::cos(ph), sa * std::sin(ph));
    sum += std::abs(r - ree) / ree;
  }
  return sum / 72.0;
}

ShapeIndices shape_indices(const Outline& outline, std::optional<double> thickness,
                           double inscribed) {
  if (outline.rows() < 3)
    throw std::invalid_argument("shape_indices: outline has " + std::to_string(outline.rows()) +
                                " points, need >= 3");
  ShapeIndices s;
  s.area = area(outline);
  if (!(s.area > 0)) throw std::invalid_argument("shape_indices: outline has zero area");
  s.perimeter = perimeter(outline);
  s.equivalent_diameter = std::sqrt(4 * s.area / std::numbers::pi);
  // I and L from the calipers (shape/README.md, "Size measure"): I = minimum Feret width,
  // L = the extent orthogonal to it, both stable under rotation.
  const Feret f = feret_diameters(outline);
  s.width = f.min;
  s.length = std::max(f.orthogonal, f.min);
  s.feret_max = f.max;
  s.feret_min = f.min;
  s.inscribed_radius = inscribed >= 0 ? inscribed : inscribed_radius(outline);
  {
    std::vector<cv::Point2f> pts(outline.rows());
    const Eigen::Vector2d c0 = outline.colwise().mean().transpose();
    for (Eigen::Index i = 0; i < outline.rows(); ++i)
      pts[i] = cv::Point2f(static_cast<float>(outline(i, 0) - c0.x()),
                           static_cast<float>(outline(i, 1) - c0.y()));
    cv::Point2f cc;
    float r = 0;
    cv::minEnclosingCircle(pts, cc, r);
    s.circumscribed_radius = r;
  }
  s.elongation = s.length > 0 ? s.width / s.length : 0;
  s.thickness = std::numeric_limits<double>::quiet_NaN();
  s.flatness = std::numeric_limits<double>::quiet_NaN();
  if (thickness && *thickness > 0) {
    s.thickness = *thickness;
    s.flatness = s.width > 0 ? s.thickness / s.width : 0;
  }
  s.zingg = zingg_class(s.elongation, s.flatness);
  s.circularity = 4 * std::numbers::pi * s.area / (s.perimeter * s.perimeter);
  const Outline hull = convex_hull(outline);
  s.solidity = s.area / area(hull);
  s.convexity = perimeter(hull) / s.perimeter;
  s.rectangularity = s.area / (s.length * s.width);
  s.circle_ratio = s.circumscribed_radius > 0 ? s.inscribed_radius / s.circumscribed_radius : 0;
  const auto [r, n] = corner_roundness(outline, s.inscribed_radius);
  s.roundness = r;
  s.n_corners = n;
  s.angularity = radius_angularity(outline);
  return s;
}

}  // namespace shape

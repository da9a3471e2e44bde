#include "shape/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace shape {
namespace {

constexpr double kPi = std::numbers::pi;

// SplitMix64 (Steele, Lea & Flood 2014): portable, so scenes are identical everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int a, int b) { return a + static_cast<int>(uniform() * (b - a + 1)) % (b - a + 1); }
  /// Box-Muller, both values of each pair used (the sensor noise of every pixel is drawn).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    const double r = std::sqrt(-2 * std::log(u1));
    spare_ = r * std::sin(2 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2 * kPi * u2);
  }

 private:
  std::uint64_t s_;
  double spare_ = 0;
  bool has_spare_ = false;
};

Outline from_points(const std::vector<Eigen::Vector2d>& v) {
  Outline o(static_cast<Eigen::Index>(v.size()), 2);
  for (std::size_t i = 0; i < v.size(); ++i) o.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return o;
}

// Convex polygon (counter-clockwise, y up) with corners rounded to radius r: each corner is
// an arc about the intersection of the edges offset inward by r.
Outline rounded_convex(const std::vector<Eigen::Vector2d>& v, double r, int arc_points = 10) {
  const int n = static_cast<int>(v.size());
  if (r <= 0) return from_points(v);
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p0 = v[(i - 1 + n) % n], p1 = v[i], p2 = v[(i + 1) % n];
    const Eigen::Vector2d e1 = (p1 - p0).normalized(), e2 = (p2 - p1).normalized();
    const Eigen::Vector2d n1(e1.y(), -e1.x()), n2(e2.y(), -e2.x());  // outward normals (CCW)
    // Centre: p1 - r (n1 + n2) / (1 + n1.n2) lies at distance r from both edges.
    const Eigen::Vector2d c = p1 - r * (n1 + n2) / (1 + n1.dot(n2));
    double a0 = std::atan2(n1.y(), n1.x()), a1 = std::atan2(n2.y(), n2.x());
    while (a1 < a0) a1 += 2 * kPi;
    for (int k = 0; k <= arc_points; ++k) {
      const double a = a0 + (a1 - a0) * k / arc_points;
      out.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  return from_points(out);
}

Outline ellipse(double a, double b, Rng& rng, double bump) {
  double eps[7] = {0}, ph[7] = {0};
  for (int k = 3; k <= 6; ++k) {
    eps[k] = rng.uniform(0, bump);
    ph[k] = rng.uniform(0, 2 * kPi);
  }
  constexpr int kN = 160;
  Outline o(kN, 2);
  for (int i = 0; i < kN; ++i) {
    const double t = 2 * kPi * i / kN;
    double d = 1;
    for (int k = 3; k <= 6; ++k) d += eps[k] * std::cos(k * t + ph[k]);
    o.row(i) << a * std::cos(t) * d, b * std::sin(t) * d;
  }
  return o;
}

struct Body {
  ShapeClass shape;
  Outline plan;  // body frame, centred, long axis on x, y up [px]
  double s;      // thickness S [px]
  double side_round;
};

Body make_body(ShapeClass c, double L, Rng& rng) {
  Body b{c, Outline(), 0, 0};
  switch (c) {
    case ShapeClass::kEllipsoid: {
      const double I = L * rng.uniform(0.55, 0.95);
      b.plan = ellipse(L / 2, I / 2, rng, 0.015);
      b.s = I * rng.uniform(0.65, 0.95);
      break;
    }
    case ShapeClass::kCone: {
      const double I = L * rng.uniform(0.55, 1.0);
      const double xc = rng.uniform(-0.3, 0.3) * L;
      b.plan = rounded_convex({{-L / 2, -I / 2}, {L / 2, -I / 2}, {xc, I / 2}},
                              rng.uniform(0.02, 0.05) * I);
      b.s = I * rng.uniform(0.6, 1.0);
      b.side_round = 0.03;
      break;
    }
    case ShapeClass::kPrism: {
      const double I = L * rng.uniform(0.62, 0.95);
      const double j = 0.03 * I;
      b.plan = rounded_convex({{-L / 2 + rng.uniform(-j, j), -I / 2 + rng.uniform(-j, j)},
                               {L / 2 + rng.uniform(-j, j), -I / 2 + rng.uniform(-j, j)},
                               {L / 2 + rng.uniform(-j, j), I / 2 + rng.uniform(-j, j)},
                               {-L / 2 + rng.uniform(-j, j), I / 2 + rng.uniform(-j, j)}},
                              rng.uniform(0.01, 0.04) * I);
      b.s = I * rng.uniform(0.6, 1.0);
      b.side_round = 0.02;
      break;
    }
    case ShapeClass::kCylinder: {
      const double I = L * rng.uniform(0.25, 0.42);
      b.plan = rounded_convex({{-L / 2, -I / 2}, {L / 2, -I / 2}, {L / 2, I / 2}, {-L / 2, I / 2}},
                              rng.uniform(0.03, 0.12) * I);
      b.s = I * rng.uniform(0.88, 1.0);
      b.side_round = 0.05;
      break;
    }
    case ShapeClass::kSheet: {
      const double I = L * rng.uniform(0.5, 0.95);
      if (rng.uniform() < 0.5) {
        b.plan = ellipse(L / 2, I / 2, rng, 0.02);
      } else {
        const int k = rng.integer(5, 8);
        std::vector<double> ang(k);
        for (int i = 0; i < k; ++i) ang[i] = 2 * kPi * (i + rng.uniform(-0.25, 0.25)) / k;
        std::sort(ang.begin(), ang.end());
        std::vector<Eigen::Vector2d> v;
        for (double a : ang) v.push_back({L / 2 * std::cos(a), I / 2 * std::sin(a)});
        b.plan = rounded_convex(v, rng.uniform(0.03, 0.1) * I);
      }
      b.s = I * rng.uniform(0.12, 0.38);
      b.side_round = 0.1;
      break;
    }
  }
  return b;
}

Outline transform(const Outline& p, double ang, const Eigen::Vector2d& t) {
  const double c = std::cos(ang), s = std::sin(ang);
  Outline o(p.rows(), 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    o.row(i) << c * p(i, 0) - s * p(i, 1) + t.x(), s * p(i, 0) + c * p(i, 1) + t.y();
  return o;
}

// Side silhouette (y up, ground at 0) over the horizontal span [x0, x1].
Outline side_silhouette(const Body& b, double x0, double x1, Rng& rng) {
  const double w = x1 - x0, s = b.s;
  const double r = std::min(w, s) * b.side_round;
  switch (b.shape) {
    case ShapeClass::kEllipsoid: {
      Outline e = ellipse(w / 2, s / 2, rng, 0.01);
      e.col(0).array() += (x0 + x1) / 2;
      e.col(1).array() += s / 2;
      return e;
    }
    case ShapeClass::kCone: {
      const double xa = rng.uniform(x0 + 0.2 * w, x1 - 0.2 * w);
      return rounded_convex({{x0, 0}, {x1, 0}, {xa, s}}, r);
    }
    default:
      return rounded_convex({{x0, 0}, {x1, 0}, {x1, s}, {x0, s}}, r);
  }
}

bool point_in(const Outline& p, double x, double y) {
  bool in = false;
  for (Eigen::Index i = 0, j = p.rows() - 1; i < p.rows(); j = i++) {
    if ((p(i, 1) > y) != (p(j, 1) > y) &&
        x < (p(j, 0) - p(i, 0)) * (y - p(i, 1)) / (p(j, 1) - p(i, 1)) + p(i, 0))
      in = !in;
  }
  return in;
}

bool overlaps(const Outline& a, const Outline& b) {
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    if (point_in(b, a(i, 0), a(i, 1))) return true;
  for (Eigen::Index i = 0; i < b.rows(); ++i)
    if (point_in(a, b(i, 0), b(i, 1))) return true;
  return false;
}

double circum(const Outline& p) { return p.rowwise().norm().maxCoeff(); }

// Image rows point down: flip a y-up outline into image coordinates about height h.
Outline to_image(const Outline& p, double h) {
  Outline o = p;
  o.col(1) = h - p.col(1).array();
  return o;
}

std::vector<cv::Point> to_cv(const Outline& p, int shift) {
  std::vector<cv::Point> v(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    v[i] = cv::Point(static_cast<int>(std::lround(p(i, 0) * (1 << shift))),
                     static_cast<int>(std::lround(p(i, 1) * (1 << shift))));
  return v;
}

struct Look {
  bool dark;
  cv::Vec3f bg;
  double grad_dir, grad;
};

// Renders outlines (image coordinates) into a photo: lit background, shadows, particles with
// a side-lit shading, sensor noise. Pixel (x, y) is the unit square centred at (x, y).
Image render(int w, int h, const std::vector<Outline>& outlines, const Look& look,
             const SyntheticSettings& s, Rng& rng, bool shadows) {
  constexpr int kShift = 4;
  // fillPoly's sub-pixel vertices use pixel-centre coordinates, as shape/ does.
  auto poly = [&](const Outline& o) { return to_cv(o, kShift); };
  cv::Mat img(h, w, CV_32FC3);
  cv::Mat light(h, w, CV_32F);
  const double cx = std::cos(look.grad_dir), sy = std::sin(look.grad_dir);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x - w / 2.0) / w, v = (y - h / 2.0) / h;
      light.at<float>(y, x) =
          static_cast<float>(1 + look.grad * (u * cx + v * sy) - 0.15 * (u * u + v * v));
      img.at<cv::Vec3f>(y, x) = look.bg * light.at<float>(y, x);
    }
  if (shadows && !look.dark && s.shadow_strength > 0) {
    cv::Mat sh = cv::Mat::zeros(h, w, CV_8U);
    for (const Outline& o : outlines) {
      Outline q = o;
      q.col(0).array() += 3;
      q.col(1).array() += 3;
      cv::fillPoly(sh, std::vector<std::vector<cv::Point>>{poly(q)}, cv::Scalar(255), cv::LINE_AA,
                   kShift);
    }
    cv::GaussianBlur(sh, sh, cv::Size(0, 0), 2.5);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        img.at<cv::Vec3f>(y, x) *=
            static_cast<float>(1 - s.shadow_strength * sh.at<std::uint8_t>(y, x) / 255.0);
  }
  for (const Outline& o : outlines) {
    // Exact-area coverage: the crop rasterised at 4x without anti-aliasing, area-averaged
    // (OpenCV's LINE_AA fill adds a half-pixel rim, which would bias every size).
    const cv::Rect cbox =
        (cv::boundingRect(to_cv(o, 0)) + cv::Size(6, 6) - cv::Point(3, 3)) & cv::Rect(0, 0, w, h);
    cv::Mat hi = cv::Mat::zeros(cbox.height * 4, cbox.width * 4, CV_8U);
    Outline q = o;
    q.col(0) = (q.col(0).array() - cbox.x + 0.5) * 4 - 0.5;
    q.col(1) = (q.col(1).array() - cbox.y + 0.5) * 4 - 0.5;
    cv::fillPoly(hi, std::vector<std::vector<cv::Point>>{to_cv(q, kShift)}, cv::Scalar(255),
                 cv::LINE_8, kShift);
    cv::Mat cover = cv::Mat::zeros(h, w, CV_8U), small;
    cv::resize(hi, small, cbox.size(), 0, 0, cv::INTER_AREA);
    small.copyTo(cover(cbox));
    const double base = look.dark ? rng.uniform(110, 190) : rng.uniform(55, 130);
    const cv::Vec3f col(static_cast<float>(base * rng.uniform(0.85, 1.0)),
                        static_cast<float>(base * rng.uniform(0.9, 1.05)),
                        static_cast<float>(base * rng.uniform(0.95, 1.15)));
    const Eigen::Vector2d c = o.colwise().mean();
    const double rad = std::max(1.0, circum(o.rowwise() - c.transpose()));
    const cv::Rect box = cv::boundingRect(to_cv(o, 0)) + cv::Size(4, 4) - cv::Point(2, 2);
    const cv::Rect r = box & cv::Rect(0, 0, w, h);
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        const float a = cover.at<std::uint8_t>(y, x) / 255.0f;
        if (a <= 0) continue;
        const float shade =
            static_cast<float>(1 + 0.12 * ((x - c.x()) * cx + (y - c.y()) * sy) / rad);
        img.at<cv::Vec3f>(y, x) =
            (1 - a) * img.at<cv::Vec3f>(y, x) + a * col * shade * light.at<float>(y, x);
      }
  }
  Image out;
  out.width = w;
  out.height = h;
  out.channels = 3;
  out.data.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const double v = img.at<cv::Vec3f>(y, x)[ch] + s.noise_sigma * rng.normal();
        out.data[(static_cast<std::size_t>(y) * w + x) * 3 + ch] =
            static_cast<std::uint8_t>(std::clamp(v + 0.5, 0.0, 255.0));  // rounded, as lround
      }
  return out;
}

LabelImage rasterise_labels(int w, int h, const std::vector<SyntheticParticle>& ps) {
  cv::Mat lab = cv::Mat::zeros(h, w, CV_32S);
  for (const auto& p : ps) {
    cv::fillPoly(lab, std::vector<std::vector<cv::Point>>{to_cv(p.plan_px, 4)}, cv::Scalar(p.label),
                 cv::LINE_8, 4);
  }
  LabelImage l;
  l.width = w;
  l.height = h;
  l.labels.assign(lab.ptr<int>(), lab.ptr<int>() + lab.total());
  return l;
}

void set_truth(SyntheticParticle& p) {
  const Feret f = feret_diameters(p.plan_px);
  p.length_px = std::max(f.orthogonal, f.min);
  p.width_px = f.min;
  p.area_px = area(p.plan_px);
}

}  // namespace

int n_synthetic_scenes(const SyntheticSettings& s) { return s.n_scatter_scenes + s.n_row_scenes; }

SyntheticScene make_synthetic_scene(const SyntheticSettings& s, int index) {
  if (index < 0 || index >= n_synthetic_scenes(s))
    throw std::invalid_argument("synthetic scene index " + std::to_string(index) +
                                " out of range [0, " + std::to_string(n_synthetic_scenes(s)) + ")");
  Rng rng(s.seed * 1000003ULL + static_cast<std::uint64_t>(index) * 7919ULL + 17);
  SyntheticScene sc;
  sc.is_row = index >= s.n_scatter_scenes;
  char name[32];
  std::snprintf(name, sizeof name, "%s_%03d", sc.is_row ? "row" : "scatter",
                sc.is_row ? index - s.n_scatter_scenes : index);
  sc.name = name;
  Look look;
  look.dark = rng.uniform() < 0.4;
  const double g = look.dark ? rng.uniform(20, 45) : rng.uniform(190, 235);
  look.bg = cv::Vec3f(static_cast<float>(g * rng.uniform(0.92, 1.0)), static_cast<float>(g),
                      static_cast<float>(g * rng.uniform(0.95, 1.03)));
  look.grad_dir = rng.uniform(0, 2 * kPi);
  look.grad = s.lighting_gradient * rng.uniform(0.5, 1.0);
  sc.dark_background = look.dark;
  auto random_class = [&] { return static_cast<ShapeClass>(rng.integer(0, kNumShapeClasses - 1)); };
  auto random_length = [&] {
    // Log-uniform sizes: as many small particles as large ones per octave.
    return std::exp(rng.uniform(std::log(s.min_length_px), std::log(s.max_length_px)));
  };
  std::vector<Body> bodies;
  if (!sc.is_row) {
    const int w = s.scatter_width_px, h = s.scatter_height_px;
    const double margin = 8;
    for (int k = 0, tries = 0; k < s.particles_per_scatter && tries < 400; ++tries) {
      Body b = make_body(random_class(), random_length(), rng);
      const double ang = rng.uniform(0, 2 * kPi);
      const Outline local = transform(b.plan, ang, {0, 0});
      const double rb = circum(local);
      Eigen::Vector2d pos;
      int touching = 0;
      const bool touch = !sc.particles.empty() && rng.uniform() < s.touching_fraction;
      if (touch) {
        // Slide towards a random earlier particle until the outlines first overlap.
        const SyntheticParticle& a =
            sc.particles[rng.integer(0, static_cast<int>(sc.particles.size()) - 1)];
        if (a.touching) continue;
        const Eigen::Vector2d ca = a.plan_px.colwise().mean();
        const double ra = circum(a.plan_px.rowwise() - ca.transpose());
        const double dir = rng.uniform(0, 2 * kPi);
        const Eigen::Vector2d u(std::cos(dir), std::sin(dir));
        double dist = ra + rb + 1;
        for (; dist > 0; dist -= 0.5)
          if (overlaps(transform(local, 0, ca + dist * u), a.plan_px)) break;
        pos = ca + (dist + 0.25) * u;
        touching = a.label;
      } else {
        pos = {rng.uniform(rb + margin, w - rb - margin),
               rng.uniform(rb + margin, h - rb - margin)};
      }
      const Outline placed = transform(local, 0, pos);
      if (placed.col(0).minCoeff() < margin || placed.col(1).minCoeff() < margin ||
          placed.col(0).maxCoeff() > w - margin || placed.col(1).maxCoeff() > h - margin)
        continue;
      bool clash = false;
      for (const auto& o : sc.particles) {
        if (o.label == touching) continue;
        const Eigen::Vector2d co = o.plan_px.colwise().mean();
        if ((co - pos).norm() > circum(o.plan_px.rowwise() - co.transpose()) + rb + 6) continue;
        // Keep a gap of a few pixels to everyone but the partner.
        Outline grown = transform(local * 1.0, 0, pos);
        const Eigen::Vector2d cg = pos;
        grown = ((grown.rowwise() - cg.transpose()) * ((rb + 4) / rb)).rowwise() + cg.transpose();
        if (overlaps(grown, o.plan_px)) clash = true;
      }
      if (clash) continue;
      SyntheticParticle p;
      p.label = static_cast<int>(sc.particles.size()) + 1;
      p.shape = b.shape;
      p.plan_px = placed;
      p.thickness_px = b.s;
      p.touching = touching;
      set_truth(p);
      if (touching) sc.particles[touching - 1].touching = p.label;
      sc.particles.push_back(std::move(p));
      ++k;
    }
    std::vector<Outline> outlines;
    for (const auto& p : sc.particles) outlines.push_back(p.plan_px);
    sc.plan = render(w, h, outlines, look, s, rng, true);
    sc.plan_labels = rasterise_labels(w, h, sc.particles);
  } else {
    const int n = s.particles_per_row;
    const double slot = s.max_length_px + 30;
    const int w = static_cast<int>(n * slot + 40), h = static_cast<int>(s.max_length_px + 60);
    const int side_h = static_cast<int>(s.max_length_px + 40);
    std::vector<Outline> plan_outlines, side_outlines;
    for (int k = 0; k < n; ++k) {
      Body b = make_body(random_class(), random_length(), rng);
      const double ang = rng.uniform(-0.3, 0.3) + (rng.uniform() < 0.5 ? 0 : kPi);
      const Eigen::Vector2d pos(20 + slot * (k + 0.5) + rng.uniform(-8, 8),
                                h / 2.0 + rng.uniform(-10, 10));
      const Outline placed = transform(b.plan, ang, pos);
      const double x0 = placed.col(0).minCoeff(), x1 = placed.col(0).maxCoeff();
      SyntheticParticle p;
      p.label = k + 1;
      p.shape = b.shape;
      p.plan_px = placed;
      p.thickness_px = b.s;
      // The side image's ground line is 15 px above its bottom edge; y up -> image rows.
      p.side_px = to_image(side_silhouette(b, x0, x1, rng), side_h - 15.0);
      set_truth(p);
      plan_outlines.push_back(p.plan_px);
      side_outlines.push_back(p.side_px);
      sc.particles.push_back(std::move(p));
    }
    sc.plan = render(w, h, plan_outlines, look, s, rng, true);
    sc.side = render(w, side_h, side_outlines, look, s, rng, false);
    sc.plan_labels = rasterise_labels(w, h, sc.particles);
  }
  return sc;
}

std::string synthetic_labels_csv(const std::vector<SyntheticScene>& scenes, double mm_per_px) {
  std::ostringstream o;
  o << "scene,label,class,L_px,I_px,S_px,area_px,d_eq_px,L_mm,I_mm,S_mm,d_eq_mm,touching\n";
  for (const auto& sc : scenes)
    for (const auto& p : sc.particles) {
      const double deq = std::sqrt(4 * p.area_px / kPi);
      o << sc.name << ',' << p.label << ',' << to_string(p.shape) << ',' << p.length_px << ','
        << p.width_px << ',' << p.thickness_px << ',' << p.area_px << ',' << deq << ','
        << p.length_px * mm_per_px << ',' << p.width_px * mm_per_px << ','
        << p.thickness_px * mm_per_px << ',' << deq * mm_per_px << ',' << p.touching << '\n';
    }
  return o.str();
}

RulerScene make_ruler_scene(const RulerSceneSettings& s) {
  constexpr int kSuper = 4;  // supersampling per axis
  const int w = s.width_px, h = s.height_px;
  const double a = s.angle_deg * kPi / 180;
  const Eigen::Vector2d u(std::cos(a), std::sin(a)), n(-u.y(), u.x());
  const double margin = 0.6 * s.period_px + 10;
  const double len = s.n_ticks * s.period_px + 2 * margin;
  const Eigen::Vector2d c(0.5 * w, 0.5 * h);
  const Eigen::Vector2d o = c - 0.5 * len * u - 0.5 * s.ruler_width_px * n;  // tick edge, start
  auto quad = [&](double t0, double t1, double s0, double s1) {
    return from_points(
        {o + t0 * u + s0 * n, o + t1 * u + s0 * n, o + t1 * u + s1 * n, o + t0 * u + s1 * n});
  };
  RulerScene sc;
  sc.ruler_px = quad(0, len, 0, s.ruler_width_px);
  for (Eigen::Index i = 0; i < 4; ++i)
    if (sc.ruler_px(i, 0) < 2 || sc.ruler_px(i, 0) > w - 3 || sc.ruler_px(i, 1) < 2 ||
        sc.ruler_px(i, 1) > h - 3)
      throw std::invalid_argument("make_ruler_scene: a ruler of " + std::to_string(len) +
                                  " px does not fit in the photo at this angle");
  Rng rng(s.seed);
  const Outline clear_zone = quad(-12, len + 12, -12, s.ruler_width_px + 12);
  for (int g = 0, tries = 0; g < s.n_grains && tries < 2000; ++tries) {
    const double ga = rng.uniform(14, 40), gb = ga * rng.uniform(0.55, 0.95);
    const double gx = rng.uniform(ga + 4, w - ga - 4), gy = rng.uniform(ga + 4, h - ga - 4);
    const double th = rng.uniform(0, kPi);
    std::vector<Eigen::Vector2d> v;
    for (int k = 0; k < 48; ++k) {
      const double t = 2 * kPi * k / 48;
      v.emplace_back(gx + ga * std::cos(t) * std::cos(th) - gb * std::sin(t) * std::sin(th),
                     gy + ga * std::cos(t) * std::sin(th) + gb * std::sin(t) * std::cos(th));
    }
    const Outline e = from_points(v);
    if (s.draw_ruler && overlaps(e, clear_zone)) continue;
    bool free = true;
    for (const Outline& q : sc.grains) free = free && !overlaps(e, q);
    if (!free) continue;
    sc.grains.push_back(e);
    ++g;
  }
  cv::Mat big(h * kSuper, w * kSuper, CV_8UC3, cv::Scalar(95, 85, 70));
  auto fill = [&](const Outline& p, const cv::Scalar& col) {
    Outline q = (p.array() + 0.5) * kSuper - 0.5;  // pixel centres at integers at both scales
    cv::fillPoly(big, std::vector<std::vector<cv::Point>>{to_cv(q, 4)}, col, cv::LINE_8, 4);
  };
  for (const Outline& g : sc.grains)
    fill(g, cv::Scalar(rng.uniform(90, 130), rng.uniform(120, 170), rng.uniform(150, 200)));
  if (s.draw_ruler) {
    fill(sc.ruler_px, cv::Scalar(200, 225, 235));
    for (int i = 0; i <= s.n_ticks; ++i) {
      const double t = margin + i * s.period_px;
      const double l = s.ruler_width_px * (i % 10 == 0 ? 0.55 : i % 5 == 0 ? 0.4 : 0.25);
      fill(quad(t - 0.5 * s.tick_width_px, t + 0.5 * s.tick_width_px, 0, l),
           cv::Scalar(30, 30, 30));
    }
  } else {
    sc.ruler_px.resize(0, 2);
  }
  cv::Mat small;
  cv::resize(big, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  cv::Mat f;
  small.convertTo(f, CV_32FC3);
  if (s.blur_sigma_px > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), s.blur_sigma_px);
  // Background texture (blurred noise, sigma 3 px) and sensor noise.
  cv::Mat tex(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) tex.at<float>(y, x) = static_cast<float>(rng.normal() * 40);
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 3);
  sc.photo.width = w;
  sc.photo.height = h;
  sc.photo.channels = 3;
  sc.photo.data.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        const double v =
            f.at<cv::Vec3f>(y, x)[ch] + tex.at<float>(y, x) + s.noise_sigma * rng.normal();
        sc.photo.data[(static_cast<std::size_t>(y) * w + x) * 3 + ch] =
            static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
  return sc;
}

}  // namespace shape

#include "shape/fourier_descriptors.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace shape {
namespace {

constexpr double kPi = std::numbers::pi;

// An irregular outline: a disc with a few harmonic bumps.
Outline bumpy(int n = 900) {
  Outline o(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    const double r =
        40 * (1 + 0.25 * std::cos(2 * t) + 0.08 * std::cos(3 * t + 0.4) + 0.04 * std::sin(5 * t));
    o.row(i) << r * std::cos(t), r * std::sin(t);
  }
  return o;
}

TEST(FourierDescriptors, DiscHasOnlyTheFirstHarmonic) {
  const Outline c = test::ellipse_outline(50, 50, 1440);
  const ComplexDescriptors z = complex_descriptors(c);
  for (int k = 1; k <= 10; ++k) EXPECT_LT(z.minus(k), 1e-4) << k;
  for (int k = 2; k <= 10; ++k) EXPECT_LT(z.plus(k), 1e-4) << k;
  const RadialDescriptors r = radial_descriptors(c);
  EXPECT_NEAR(r.mean_radius, 50, 0.01);
  for (int m = 1; m <= 64; ++m) EXPECT_LT(r.d[m], 1e-3) << m;
  EXPECT_NEAR(elliptic_descriptors(c).first_minor_major, 1.0, 1e-4);
}

// Ellipse 150 x 50 against direct evaluations of the definitions on the exact curve (no FFT, no
// polygon): DEFINITIONS.md's check values (0.523, 0.417, 0.411) are for a pixel raster of this
// ellipse, whose pixel-centre contour is slightly thinner, so they differ by ~1-2 %.
TEST(FourierDescriptors, EllipseMatchesDirectEvaluation) {
  const double a = 75, b = 25;
  const Outline e = test::ellipse_outline(a, b, 7200);
  // Radial: r(theta) in closed form, direct DFT at the same 128 rays.
  std::complex<double> c0 = 0, c2 = 0;
  for (int k = 0; k < 128; ++k) {
    const double th = 2 * kPi * k / 128;
    const double r = a * b / std::hypot(b * std::cos(th), a * std::sin(th));
    c0 += r / 128.0;
    c2 += r * std::polar(1.0, -2 * th) / 128.0;
  }
  EXPECT_NEAR(radial_descriptors(e).d[2], 2 * std::abs(c2) / c0.real(), 1e-4);
  EXPECT_NEAR(radial_descriptors(e).d[2], 0.523, 0.01);  // DEFINITIONS.md raster value
  // Complex and elliptic: the curve parametrised by arc length s (fine quadrature), first
  // harmonics by direct integration.
  const int n = 200000;
  std::vector<double> s(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    const double t0 = 2 * kPi * i / n, t1 = 2 * kPi * (i + 1) / n;
    s[i + 1] =
        s[i] + std::hypot(a * (std::cos(t1) - std::cos(t0)), b * (std::sin(t1) - std::sin(t0)));
  }
  std::complex<double> zp = 0, zm = 0;
  double a1 = 0, b1 = 0, c1 = 0, d1 = 0;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * (i + 0.5) / n, phi = 2 * kPi * (s[i] + s[i + 1]) / 2 / s[n];
    const double ds = (s[i + 1] - s[i]) / s[n];
    const std::complex<double> z(a * std::cos(t), b * std::sin(t));
    zp += z * std::polar(1.0, -phi) * ds;
    zm += z * std::polar(1.0, phi) * ds;
    a1 += 2 * z.real() * std::cos(phi) * ds;
    b1 += 2 * z.real() * std::sin(phi) * ds;
    c1 += 2 * z.imag() * std::cos(phi) * ds;
    d1 += 2 * z.imag() * std::sin(phi) * ds;
  }
  EXPECT_NEAR(complex_descriptors(e).minus(1), std::abs(zm) / std::abs(zp), 1e-3);
  EXPECT_NEAR(complex_descriptors(e).minus(1), 0.417, 0.01);
  // Minor/major ratio of harmonic 1 = ratio of the singular values of [a1 b1; c1 d1].
  Eigen::Matrix2d m;
  m << a1, b1, c1, d1;
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(m).singularValues();
  EXPECT_NEAR(elliptic_descriptors(e).first_minor_major, sv(1) / sv(0), 1e-3);
  EXPECT_NEAR(elliptic_descriptors(e).first_minor_major, 0.411, 0.01);
}

TEST(FourierDescriptors, RegularPolygonsGiveKnownCoefficients) {
  const Outline tri = test::regular_polygon(3, 60, 0.1);
  const Outline sq = test::regular_polygon(4, 60, 0.2);
  // Arc-length sampled regular k-gon: |Z_(1-k)| / |Z_1| = 1 / (k-1)^2 (Bowman et al. 2001).
  EXPECT_NEAR(complex_descriptors(tri).minus(2), 0.25, 0.002);
  EXPECT_NEAR(complex_descriptors(sq).minus(3), 1.0 / 9, 0.002);
  EXPECT_LT(complex_descriptors(sq).minus(1), 1e-6);  // no elongation
  EXPECT_NEAR(radial_descriptors(tri).d[3], 0.275, 0.002);
  EXPECT_NEAR(radial_descriptors(sq).d[4], 0.140, 0.002);
  // Kuhl & Giardina: triangle harmonic 2 amplitude sqrt(2)/4, square harmonic 3 sqrt(2)/9.
  EXPECT_NEAR(elliptic_descriptors(tri).amplitude[2], std::sqrt(2.0) / 4, 0.002);
  EXPECT_NEAR(elliptic_descriptors(sq).amplitude[3], std::sqrt(2.0) / 9, 0.002);
}

TEST(FourierDescriptors, InvariantToRotationScaleTranslationAndStart) {
  const Outline a = bumpy();
  const Outline b = test::restart(test::rotate_scale_shift(a, 1.1, 2.7, 300, -50), 317);
  const ComplexDescriptors za = complex_descriptors(a), zb = complex_descriptors(b);
  for (int k = -6; k <= 6; ++k) {
    if (k == 0) continue;
    const int i = (k + 128) % 128;
    EXPECT_NEAR(std::abs(za.coeff[i] - zb.coeff[i]), 0.0, 2e-3) << "Z_" << k;
  }
  const RadialDescriptors ra = radial_descriptors(a), rb = radial_descriptors(b);
  for (int m = 1; m <= 10; ++m) EXPECT_NEAR(ra.d[m], rb.d[m], 2e-3) << "D" << m;
  const EllipticDescriptors ea = elliptic_descriptors(a), eb = elliptic_descriptors(b);
  EXPECT_NEAR(ea.first_minor_major, eb.first_minor_major, 1e-6);
  for (int h = 2; h <= 10; ++h) EXPECT_NEAR(ea.amplitude[h], eb.amplitude[h], 1e-6) << h;
  // And the image-frame orientation (reversed vertex order) does not matter either.
  const ComplexDescriptors zr = complex_descriptors(a.colwise().reverse());
  EXPECT_NEAR(zr.minus(1), za.minus(1), 2e-3);
}

TEST(FourierDescriptors, RejectsBadInput) {
  const Outline c = test::ellipse_outline(5, 5, 64);
  EXPECT_THROW(complex_descriptors(c, 100), std::invalid_argument);
  EXPECT_THROW(radial_descriptors(c, 8), std::invalid_argument);
  EXPECT_THROW(complex_descriptors(Outline(2, 2)), std::invalid_argument);
  EXPECT_THROW(elliptic_descriptors(c, 1), std::invalid_argument);
}

// A convex polygon with its corners rounded by radius rho (the Minkowski sum of the polygon
// shrunk by rho with a disc), sampled densely; its exact area for the check.
Outline rounded_polygon(const std::vector<Eigen::Vector2d>& v, double rho, double* exact_area) {
  Outline o(0, 2);
  const int n = static_cast<int>(v.size());
  double a = 0, per = 0;
  for (int i = 0; i < n; ++i) {
    a += v[i].x() * v[(i + 1) % n].y() - v[(i + 1) % n].x() * v[i].y();
    per += (v[(i + 1) % n] - v[i]).norm();
  }
  a /= 2;
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p0 = v[(i + n - 1) % n], p1 = v[i], p2 = v[(i + 1) % n];
    const Eigen::Vector2d e0 = (p1 - p0).normalized(), e1 = (p2 - p1).normalized();
    const Eigen::Vector2d n0(e0.y(), -e0.x()), n1(e1.y(), -e1.x());  // outward (ccw polygon)
    // Corner centre: the vertex moved inward so both edges lie rho away.
    const double half = std::acos(std::clamp(-e0.dot(e1), -1.0, 1.0)) / 2;
    const Eigen::Vector2d bis = (-n0 - n1).normalized();
    const Eigen::Vector2d c = p1 + bis * (rho / std::sin(half));
    const double t0 = std::atan2(n0.y(), n0.x());
    double t1 = std::atan2(n1.y(), n1.x());
    if (t1 < t0) t1 += 2 * kPi;
    for (int k = 0; k <= 40; ++k) {
      const double t = t0 + (t1 - t0) * k / 40;
      pts.emplace_back(c + rho * Eigen::Vector2d(std::cos(t), std::sin(t)));
    }
  }
  // The shrunk polygon's area and perimeter give the rounded one's: A_core + P_core rho + pi rho^2.
  double inset = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d e0 = (v[i] - v[(i + n - 1) % n]).normalized(),
                          e1 = (v[(i + 1) % n] - v[i]).normalized();
    inset += 1 / std::tan(std::acos(std::clamp(-e0.dot(e1), -1.0, 1.0)) / 2);
  }
  const double per_core = per - 2 * rho * inset;
  const double a_core = a - rho * per + rho * rho * inset;
  *exact_area = a_core + per_core * rho + kPi * rho * rho;
  o.resize(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) o.row(static_cast<Eigen::Index>(i)) = pts[i];
  return o;
}

// Issue 12's check: the Fourier reconstruction of known outlines (an ellipse, a rounded
// triangle, a rounded rectangle) within 1 % in area, by the library's harmonic-count rule.
TEST(FourierFit, KnownOutlinesAreRebuiltWithin1PercentInArea) {
  const Outline ellipse = test::ellipse_outline(30, 12, 2000, 5, -3);
  double a_tri = 0, a_rect = 0;
  const Outline tri = rounded_polygon({{0, 0}, {40, 0}, {15, 30}}, 3, &a_tri);
  const Outline rect = rounded_polygon({{0, 0}, {50, 0}, {50, 20}, {0, 20}}, 4, &a_rect);
  EXPECT_NEAR(area(rect), a_rect, 1e-3 * a_rect);  // the fixture itself
  EXPECT_NEAR(area(tri), a_tri, 1e-3 * a_tri);
  struct Case {
    const char* name;
    Outline o;
    double exact;
  };
  int h_ellipse = 0, h_rect = 0;
  for (const Case& c :
       {Case{"ellipse", ellipse, kPi * 30 * 12}, Case{"rounded triangle", tri, a_tri},
        Case{"rounded rectangle", rect, a_rect}}) {
    const FourierFit f = fit_fourier_outline(c.o);
    EXPECT_TRUE(f.within_bounds) << c.name;
    EXPECT_LE(f.max_deviation, 0.015) << c.name;
    EXPECT_LE(f.area_error, 0.005) << c.name;
    EXPECT_NEAR(area(f.outline) / c.exact, 1.0, 0.01) << c.name << " with " << f.harmonics;
    EXPECT_EQ(f.outline.rows(), 128);
    // The fewest harmonics: one fewer misses a bound.
    if (f.harmonics > 2) {
      const Outline fewer = fourier_reconstruct(c.o, f.harmonics - 1);
      const Outline samples = resample_arc_length(c.o, 128);
      const double d_eq = std::sqrt(4 * area(samples) / kPi);
      const bool ok = std::abs(area(fewer) - area(samples)) / area(samples) <= 0.005 &&
                      (fewer - samples).rowwise().norm().maxCoeff() / d_eq <= 0.015;
      EXPECT_FALSE(ok) << c.name;
    }
    if (std::string(c.name) == "ellipse") h_ellipse = f.harmonics;
    if (std::string(c.name) == "rounded rectangle") h_rect = f.harmonics;
  }
  EXPECT_LE(h_ellipse, 7);       // a 2.5 : 1 ellipse in arc length: a few odd harmonics
  EXPECT_GT(h_rect, h_ellipse);  // corners need more
}

TEST(FourierFit, ReconstructionKeepsFrameAndRejectsBadInput) {
  // Every harmonic kept but the Nyquist one: the 64 arc-length samples of a smooth curve come
  // back nearly point for point.
  const Outline e = test::ellipse_outline(20, 10, 2000, 7, 4);
  const Outline r = fourier_reconstruct(e, 31, 64);
  EXPECT_NEAR(centroid(r).x(), 7, 1e-6);  // not normalised: the input's frame
  EXPECT_NEAR(centroid(r).y(), 4, 1e-6);
  const Outline samples = resample_arc_length(e, 64);
  EXPECT_LT((r - samples).rowwise().norm().maxCoeff(), 1e-3 * 20);
  EXPECT_NEAR(signed_area(r) / signed_area(samples), 1.0, 1e-4);  // same direction
  EXPECT_THROW(fourier_reconstruct(e, 0), std::invalid_argument);
  EXPECT_THROW(fourier_reconstruct(e, 64, 128), std::invalid_argument);
  EXPECT_THROW(fourier_reconstruct(e, 3, 100), std::invalid_argument);
  EXPECT_THROW(fit_fourier_outline(e, 0.0), std::invalid_argument);
  EXPECT_THROW(fit_fourier_outline(Outline(2, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace shape

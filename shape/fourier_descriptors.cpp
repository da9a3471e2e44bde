#include "shape/fourier_descriptors.hpp"

#include <fftw3.h>

#include <array>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace shape {
namespace {

bool is_power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

// Outline in the math frame (y up), counter-clockwise; throws for a degenerate one.
Outline math_frame_ccw(const Outline& outline, const char* what) {
  if (outline.rows() < 3)
    throw std::invalid_argument(std::string(what) + ": outline has " +
                                std::to_string(outline.rows()) + " points, need >= 3");
  Outline p = outline;
  p.col(1) = -p.col(1);
  if (!(area(p) > 0)) throw std::invalid_argument(std::string(what) + ": outline has zero area");
  return counter_clockwise(p);
}

// Forward DFT divided by n (numpy's fft(x)/n): FFTW_FORWARD uses exp(-2 pi i j k / n).
std::vector<std::complex<double>> dft_over_n(const std::vector<std::complex<double>>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<std::complex<double>> in = x, out(n);
  static std::mutex planner;  // FFTW's planner is not thread-safe; execution is.
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(planner);
    plan =
        fftw_plan_dft_1d(n, reinterpret_cast<fftw_complex*>(in.data()),
                         reinterpret_cast<fftw_complex*>(out.data()), FFTW_FORWARD, FFTW_ESTIMATE);
  }
  fftw_execute(plan);
  {
    std::lock_guard<std::mutex> lock(planner);
    fftw_destroy_plan(plan);
  }
  for (auto& c : out) c /= static_cast<double>(n);
  return out;
}

}  // namespace

ComplexDescriptors complex_descriptors(const Outline& outline, int n_points) {
  if (!is_power_of_two(n_points) || n_points < 8)
    throw std::invalid_argument("complex_descriptors: n_points = " + std::to_string(n_points) +
                                " must be a power of two >= 8");
  const Outline p = resample_arc_length(math_frame_ccw(outline, "complex_descriptors"), n_points);
  std::vector<std::complex<double>> z(n_points);
  for (int j = 0; j < n_points; ++j) z[j] = {p(j, 0), p(j, 1)};
  std::vector<std::complex<double>> c = dft_over_n(z);
  const int n = n_points;
  const double scale = std::abs(c[1]);
  if (!(scale > 0)) throw std::invalid_argument("complex_descriptors: |Z_1| = 0");
  // Rotation phi and start shift tau: Z_k -> Z_k exp(i phi) exp(i k tau) makes Z_1, Z_-1 real.
  const double a1 = std::arg(c[1]);
  const double am1 = std::abs(c[n - 1]) > 1e-12 * scale ? std::arg(c[n - 1]) : -a1;
  const double phi = -0.5 * (a1 + am1), tau = -0.5 * (a1 - am1);
  ComplexDescriptors d;
  d.n_points = n;
  d.coeff.assign(n, {0, 0});
  for (int idx = 1; idx < n; ++idx) {
    const int k = idx <= n / 2 ? idx : idx - n;
    d.coeff[idx] = c[idx] * std::polar(1.0, phi + k * tau) / scale;
  }
  // Fix the (phi, tau) -> (phi + pi, tau + pi) ambiguity, which flips the even-|k| coefficients.
  int best = -1;
  for (int idx = 2; idx < n; ++idx) {
    const int k = idx <= n / 2 ? idx : n - idx;
    if (k % 2 == 0 && (best < 0 || std::abs(d.coeff[idx]) > std::abs(d.coeff[best]))) best = idx;
  }
  if (best >= 0 && d.coeff[best].real() < 0)
    for (int idx = 2; idx < n; ++idx) {
      const int k = idx <= n / 2 ? idx : n - idx;
      if (k % 2 == 0) d.coeff[idx] = -d.coeff[idx];
    }
  return d;
}

double RadialDescriptors::roughness() const {
  double s = 0;
  for (std::size_t m = 8; m < d.size(); ++m) s += d[m] * d[m];
  return std::sqrt(s);
}

RadialDescriptors radial_descriptors(const Outline& outline, int n_rays) {
  if (!is_power_of_two(n_rays) || n_rays < 16)
    throw std::invalid_argument("radial_descriptors: n_rays = " + std::to_string(n_rays) +
                                " must be a power of two >= 16");
  const Outline p = math_frame_ccw(outline, "radial_descriptors");
  const Eigen::Vector2d c = centroid(p);
  const Eigen::Index m = p.rows();
  std::vector<std::complex<double>> r(n_rays);
  for (int k = 0; k < n_rays; ++k) {
    const double th = 2 * std::numbers::pi * k / n_rays;
    const Eigen::Vector2d u(std::cos(th), std::sin(th));
    double best = 0;
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Vector2d a = p.row(i).transpose() - c;
      const Eigen::Vector2d b = p.row((i + 1) % m).transpose() - c;
      const Eigen::Vector2d e = b - a;
      // Solve r u = a + s e: cross products (2D) give s and r.
      const double den = u.x() * e.y() - u.y() * e.x();
      if (std::abs(den) < 1e-300) continue;
      const double s = (a.x() * u.y() - a.y() * u.x()) / den;
      if (s < 0 || s > 1) continue;
      const double rr = (a.x() * e.y() - a.y() * e.x()) / den;
      if (rr > best) best = rr;
    }
    r[k] = best;
  }
  const std::vector<std::complex<double>> C = dft_over_n(r);
  RadialDescriptors d;
  d.n_rays = n_rays;
  d.mean_radius = C[0].real();
  if (!(d.mean_radius > 0)) throw std::invalid_argument("radial_descriptors: zero mean radius");
  d.d.resize(n_rays / 2 + 1);
  for (int k = 0; k <= n_rays / 2; ++k) d.d[k] = 2 * std::abs(C[k]) / d.mean_radius;
  return d;
}

EllipticDescriptors elliptic_descriptors(const Outline& outline, int n_harmonics) {
  if (n_harmonics < 2)
    throw std::invalid_argument(
        "elliptic_descriptors: n_harmonics = " + std::to_string(n_harmonics) + " < 2");
  const Outline p = math_frame_ccw(outline, "elliptic_descriptors");
  const Eigen::Index m = p.rows();
  std::vector<double> dx(m), dy(m), dt(m), t(m + 1, 0.0);
  for (Eigen::Index i = 0; i < m; ++i) {
    dx[i] = p((i + 1) % m, 0) - p(i, 0);
    dy[i] = p((i + 1) % m, 1) - p(i, 1);
    dt[i] = std::hypot(dx[i], dy[i]);
    t[i + 1] = t[i] + dt[i];
  }
  const double T = t[m];
  std::vector<std::array<double, 4>> h(n_harmonics);
  for (int n = 1; n <= n_harmonics; ++n) {
    const double k = T / (2.0 * n * n * std::numbers::pi * std::numbers::pi);
    double a = 0, b = 0, cc = 0, dd = 0;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (dt[i] <= 0) continue;
      const double p0 = 2 * std::numbers::pi * n * t[i] / T;
      const double p1 = 2 * std::numbers::pi * n * t[i + 1] / T;
      const double dcos = std::cos(p1) - std::cos(p0), dsin = std::sin(p1) - std::sin(p0);
      a += dx[i] / dt[i] * dcos;
      b += dx[i] / dt[i] * dsin;
      cc += dy[i] / dt[i] * dcos;
      dd += dy[i] / dt[i] * dsin;
    }
    h[n - 1] = {k * a, k * b, k * cc, k * dd};
  }
  // Kuhl & Giardina section 4: start-point phase theta_1, then rotation psi_1, then scale.
  const auto& f = h[0];
  const double th1 = 0.5 * std::atan2(2 * (f[0] * f[1] + f[2] * f[3]),
                                      f[0] * f[0] - f[1] * f[1] + f[2] * f[2] - f[3] * f[3]);
  for (int n = 1; n <= n_harmonics; ++n) {
    auto& q = h[n - 1];
    const double c = std::cos(n * th1), s = std::sin(n * th1);
    q = {q[0] * c + q[1] * s, -q[0] * s + q[1] * c, q[2] * c + q[3] * s, -q[2] * s + q[3] * c};
  }
  const double psi = std::atan2(h[0][2], h[0][0]);
  const double cp = std::cos(psi), sp = std::sin(psi);
  for (auto& q : h)
    q = {cp * q[0] + sp * q[2], cp * q[1] + sp * q[3], -sp * q[0] + cp * q[2],
         -sp * q[1] + cp * q[3]};
  const double size = std::abs(h[0][0]);
  if (!(size > 0)) throw std::invalid_argument("elliptic_descriptors: degenerate first harmonic");
  EllipticDescriptors e;
  e.amplitude.resize(n_harmonics + 1, 0.0);
  for (int n = 1; n <= n_harmonics; ++n) {
    auto q = h[n - 1];
    for (double& v : q) v /= size;
    e.amplitude[n] = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n == 1) e.first_minor_major = std::abs(q[3]);
  }
  return e;
}

namespace {

// The outline's arc-length samples and their DFT / n, in the input frame.
struct Spectrum {
  Outline samples;
  std::vector<std::complex<double>> c;
};

Spectrum spectrum(const Outline& outline, int n_points, const char* what) {
  if (!is_power_of_two(n_points) || n_points < 8)
    throw std::invalid_argument(std::string(what) + ": n_points = " + std::to_string(n_points) +
                                " must be a power of two >= 8");
  if (outline.rows() < 3 || !(area(outline) > 0))
    throw std::invalid_argument(std::string(what) + ": degenerate outline (" +
                                std::to_string(outline.rows()) + " points, zero area)");
  Spectrum s;
  s.samples = resample_arc_length(outline, n_points);
  std::vector<std::complex<double>> z(n_points);
  for (int j = 0; j < n_points; ++j) z[j] = {s.samples(j, 0), s.samples(j, 1)};
  s.c = dft_over_n(z);
  return s;
}

// sum_{|k| <= h} c_k exp(2 pi i j k / n) at j = 0..n-1 (direct sum: h and n are small).
Outline truncated_series(const std::vector<std::complex<double>>& c, int h) {
  const int n = static_cast<int>(c.size());
  Outline out(n, 2);
  for (int j = 0; j < n; ++j) {
    std::complex<double> z = c[0];
    for (int k = 1; k <= h; ++k) {
      const double a = 2 * std::numbers::pi * j * k / n;
      z += c[k] * std::polar(1.0, a) + c[n - k] * std::polar(1.0, -a);
    }
    out.row(j) << z.real(), z.imag();
  }
  return out;
}

}  // namespace

Outline fourier_reconstruct(const Outline& outline, int harmonics, int n_points) {
  const Spectrum s = spectrum(outline, n_points, "fourier_reconstruct");
  if (harmonics < 1 || harmonics >= n_points / 2)
    throw std::invalid_argument("fourier_reconstruct: harmonics = " + std::to_string(harmonics) +
                                " must be in [1, " + std::to_string(n_points / 2 - 1) + "]");
  return truncated_series(s.c, harmonics);
}

FourierFit fit_fourier_outline(const Outline& outline, double max_deviation, double max_area_error,
                               int n_points) {
  if (!(max_deviation > 0) || !(max_area_error > 0))
    throw std::invalid_argument("fit_fourier_outline: bounds must be > 0 (max_deviation " +
                                std::to_string(max_deviation) + ", max_area_error " +
                                std::to_string(max_area_error) + ")");
  const Spectrum s = spectrum(outline, n_points, "fit_fourier_outline");
  const double a0 = area(s.samples);
  const double d_eq = std::sqrt(4 * a0 / std::numbers::pi);
  FourierFit f;
  for (int h = 2; h < n_points / 2; ++h) {
    Outline r = truncated_series(s.c, h);
    f.harmonics = h;
    f.area_error = std::abs(area(r) - a0) / a0;
    f.max_deviation = (r - s.samples).rowwise().norm().maxCoeff() / d_eq;
    f.outline = std::move(r);
    f.within_bounds = f.area_error <= max_area_error && f.max_deviation <= max_deviation;
    if (f.within_bounds) break;
  }
  return f;
}

}  // namespace shape

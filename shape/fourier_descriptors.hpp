#pragma once
/// \file Fourier descriptors of a closed outline (FFTW): complex-coordinate descriptors
/// (Bowman, Soga & Drummond 2001), radial r(theta) amplitudes (Ehrlich & Weinberg 1970 with the
/// normalisation of Mollon & Zhao 2012) and elliptic Fourier descriptors (Kuhl & Giardina 1982).
///
/// Every function takes the outline in image coordinates (x right, y down, any orientation,
/// any unit) and works in the math frame x right, y up, counter-clockwise, as the reference
/// definitions of ../shared/data/photos/reference/DEFINITIONS.md do.

#include <complex>
#include <vector>

#include "shape/contour.hpp"

namespace shape {

/// Complex-coordinate Fourier descriptors (Bowman, Soga & Drummond 2001, Geotechnique 51(6),
/// eqs. 1-3): the outline resampled at n points equally spaced in arc length, z = x + i y,
/// Z_k = (1/n) sum_j z_j exp(-2 pi i j k / n). Normalised for translation (Z_0 dropped),
/// scale (divided by |Z_1|), rotation and starting point (a rotation phi and a start shift tau
/// chosen so that Z_1 and Z_-1 are real and >= 0; the remaining 180-degree ambiguity is fixed
/// by making the largest even-|k| coefficient's real part >= 0).
struct ComplexDescriptors {
  int n_points = 0;  ///< n, a power of two
  /// Normalised coefficients in FFT order: index k holds Z_k (k >= 0), index n - k holds Z_-k.
  std::vector<std::complex<double>> coeff;
  /// |Z_-k| / |Z_1| [-], k >= 1: Z_-1 ~ elongation, Z_-2 ~ triangularity, Z_-3 ~ squareness.
  double minus(int k) const { return std::abs(coeff[n_points - k]); }
  /// |Z_+k| / |Z_1| [-], k >= 2: Z_+2 ~ asymmetry (Bowman's signature descriptors).
  double plus(int k) const { return std::abs(coeff[k]); }
};

/// \pre n_points a power of two >= 8. \throws std::invalid_argument otherwise or for a
/// degenerate outline (zero length or area).
ComplexDescriptors complex_descriptors(const Outline& outline, int n_points = 128);

/// Radial Fourier amplitudes (Mollon & Zhao 2012, Granular Matter 14, eqs. 1-3): r_k is the
/// distance from the area centroid to the outermost crossing of the ray at theta_k = 2 pi k/n
/// with the outline; C = FFT(r)/n; D_m = 2 |C_m| / C_0. D_2 ~ elongation, D_3 ~ triangularity,
/// D_4 ~ squareness, D_8 and beyond ~ roughness.
struct RadialDescriptors {
  int n_rays = 0;          ///< n, a power of two
  double mean_radius = 0;  ///< C_0 [outline unit]
  std::vector<double> d;   ///< d[m] = D_m [-] for m = 0 .. n/2 (d[0] = 2 by the formula)
  /// Roughness sqrt(sum_{m >= 8} D_m^2) [-] (Mollon & Zhao's small-scale band D8..D64).
  double roughness() const;
};

/// \pre n_rays a power of two >= 16. \throws std::invalid_argument as complex_descriptors.
RadialDescriptors radial_descriptors(const Outline& outline, int n_rays = 128);

/// Elliptic Fourier descriptors (Kuhl & Giardina 1982, CGIP 18, eqs. 6-7 and the normalisation
/// of section 4, as pyefd's normalize_efd): harmonics 1..n_harmonics of the closed polygon with
/// the chord-length parameter, rotated to the first ellipse's major axis, scaled by its
/// semi-major axis. Only rotation-safe quantities are kept (the signs have a 180-degree
/// ambiguity).
struct EllipticDescriptors {
  double first_minor_major = 0;   ///< |d_1*|: minor/major ratio of harmonic 1 [-] (1 = disk)
  std::vector<double> amplitude;  ///< amplitude[h] = sqrt(a^2+b^2+c^2+d^2) of harmonic h [-]
};

/// \throws std::invalid_argument for a degenerate outline or n_harmonics < 2.
EllipticDescriptors elliptic_descriptors(const Outline& outline, int n_harmonics = 10);

/// The outline rebuilt from its complex Fourier series truncated at `harmonics` (Bowman, Soga
/// & Drummond 2001, eq. 1 with |k| <= harmonics): the outline resampled at n_points points
/// equally spaced in arc length, z_j = x_j + i y_j, Z_k = (1/n) sum_j z_j exp(-2 pi i j k / n),
/// and z(t_j) = sum_{|k| <= harmonics} Z_k exp(2 pi i j k / n). In the input's frame, unit,
/// direction and starting point (no normalisation), n_points points.
/// \pre n_points a power of two >= 8, 1 <= harmonics < n_points / 2.
/// \throws std::invalid_argument otherwise or for a degenerate outline.
Outline fourier_reconstruct(const Outline& outline, int harmonics, int n_points = 128);

/// A truncated Fourier series fitted to an outline by the reconstruction-error rule below.
struct FourierFit {
  int harmonics = 0;           ///< the fewest harmonics meeting both bounds
  Outline outline;             ///< fourier_reconstruct(outline, harmonics, n_points)
  double area_error = 0;       ///< |A_fit - A| / A [-]
  double max_deviation = 0;    ///< max_j |z_fit(t_j) - z(t_j)| / d_eq [-] (same t: no sliding)
  bool within_bounds = false;  ///< false: even n_points/2 - 1 harmonics missed a bound
};

/// The reconstruction-error rule of the shape library: the fewest harmonics N (from 2) whose
/// reconstruction deviates from the resampled outline by at most max_deviation x d_eq at every
/// point and whose area is within max_area_error of the outline's. If none does, the most
/// (n_points / 2 - 1) with within_bounds = false.
/// \throws std::invalid_argument as fourier_reconstruct, or for a bound <= 0.
FourierFit fit_fourier_outline(const Outline& outline, double max_deviation = 0.015,
                               double max_area_error = 0.005, int n_points = 128);

}  // namespace shape

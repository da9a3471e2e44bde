#include "pipelines/repose/heap_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pipelines {

std::vector<SectorProfile> surface_profiles(const std::vector<dem::Vec3>& centres,
                                            const std::vector<double>& radii,
                                            const dem::Vec3& centre, int n_sectors,
                                            double bin_width) {
  if (centres.size() != radii.size())
    throw std::invalid_argument("surface_profiles: " + std::to_string(centres.size()) +
                                " centres but " + std::to_string(radii.size()) + " radii");
  if (n_sectors < 1)
    throw std::invalid_argument("surface_profiles: n_sectors = " + std::to_string(n_sectors) +
                                "; must be >= 1");
  if (!(bin_width > 0))
    throw std::invalid_argument("surface_profiles: bin_width = " + std::to_string(bin_width) +
                                " m; must be > 0");
  const double two_pi = 2 * std::numbers::pi;
  double r_far = 0;
  for (const dem::Vec3& c : centres)
    r_far = std::max(r_far, std::hypot(c.x - centre.x, c.y - centre.y));
  const int n_bins = static_cast<int>(r_far / bin_width) + 1;
  // best[sector * n_bins + bin]: index of the highest top, -1 for an empty bin.
  std::vector<long> best(static_cast<std::size_t>(n_sectors) * n_bins, -1);
  std::vector<double> top(centres.size()), rad(centres.size());
  for (std::size_t s = 0; s < centres.size(); ++s) {
    const double dx = centres[s].x - centre.x, dy = centres[s].y - centre.y;
    rad[s] = std::hypot(dx, dy);
    top[s] = centres[s].z + radii[s];
    double phi = std::atan2(dy, dx);
    if (phi < 0) phi += two_pi;
    const int k = std::min(n_sectors - 1, static_cast<int>(phi / two_pi * n_sectors));
    const int b = std::min(n_bins - 1, static_cast<int>(rad[s] / bin_width));
    long& slot = best[static_cast<std::size_t>(k) * n_bins + b];
    if (slot < 0 || top[s] > top[slot]) slot = static_cast<long>(s);
  }
  std::vector<SectorProfile> out(n_sectors);
  for (int k = 0; k < n_sectors; ++k) {
    SectorProfile& p = out[k];
    p.azimuth_lo = two_pi * k / n_sectors;
    p.azimuth_hi = two_pi * (k + 1) / n_sectors;
    const long* row = &best[static_cast<std::size_t>(k) * n_bins];
    int peak = -1;
    for (int b = 0; b < n_bins; ++b)
      if (row[b] >= 0 && (peak < 0 || top[row[b]] > top[row[peak]])) peak = b;
    if (peak < 0) continue;
    int end = peak;
    while (end + 1 < n_bins && row[end + 1] >= 0) ++end;
    for (int b = peak; b <= end; ++b)
      if (row[b] >= 0) p.points.push_back({rad[row[b]], top[row[b]]});
    std::sort(p.points.begin(), p.points.end(),
              [](const ProfilePoint& a, const ProfilePoint& b) { return a.r < b.r; });
  }
  return out;
}

std::optional<FlankFit> fit_flank(const std::vector<ProfilePoint>& points, double z_low,
                                  double z_high) {
  std::vector<ProfilePoint> use;
  for (const ProfilePoint& p : points)
    if (p.z >= z_low && p.z <= z_high) use.push_back(p);
  if (use.size() < 3) return std::nullopt;
  // Centred sums (numerically stable for r far from 0).
  double mr = 0, mz = 0;
  for (const ProfilePoint& p : use) {
    mr += p.r;
    mz += p.z;
  }
  mr /= use.size();
  mz /= use.size();
  double srr = 0, srz = 0;
  for (const ProfilePoint& p : use) {
    srr += (p.r - mr) * (p.r - mr);
    srz += (p.r - mr) * (p.z - mz);
  }
  if (!(srr > 0)) return std::nullopt;
  FlankFit f;
  f.slope = srz / srr;
  // A line that does not fall outward is no flank: a sector of a few stragglers gave -3.3 deg
  // and pulled the mean down; it is a sector without a fit.
  if (!(f.slope < 0)) return std::nullopt;
  f.intercept = mz - f.slope * mr;
  f.angle = std::atan(-f.slope);
  f.n_points = static_cast<int>(use.size());
  f.r_min = use.front().r;
  f.r_max = use.front().r;
  double ss = 0;
  for (const ProfilePoint& p : use) {
    f.r_min = std::min(f.r_min, p.r);
    f.r_max = std::max(f.r_max, p.r);
    const double e = p.z - (f.intercept + f.slope * p.r);
    ss += e * e;
  }
  f.rms_residual = std::sqrt(ss / use.size());
  return f;
}

std::optional<double> foot_radius(const FlankFit& fit, double z_base) {
  if (!(fit.slope < 0)) return std::nullopt;
  return (z_base - fit.intercept) / fit.slope;
}

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  for (double x : v) m.mean += x;
  m.mean /= v.size();
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - m.mean) * (x - m.mean);
    m.std = std::sqrt(ss / (v.size() - 1));
  }
  return m;
}

}  // namespace pipelines

#include "shape/library.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "shape/fourier_descriptors.hpp"

namespace shape {

int SieveClasses::index_of(double size_m) const {
  for (std::size_t k = 0; k + 1 < edges_m.size(); ++k)
    if (size_m >= edges_m[k] && size_m < edges_m[k + 1]) return static_cast<int>(k);
  return -1;
}

namespace {
std::string mm(double m) {
  std::ostringstream o;
  o << std::lround(m * 1e4) / 10.0;
  return o.str();
}
}  // namespace

std::string SieveClasses::name(int k) const { return core::sieve_class_name(edges_m, k); }

void validate(const SieveClasses& s) {
  if (s.edges_m.size() < 2)
    throw std::invalid_argument("sieve classes need at least 2 edges, got " +
                                std::to_string(s.edges_m.size()));
  for (std::size_t k = 0; k < s.edges_m.size(); ++k) {
    if (!(s.edges_m[k] >= 0))
      throw std::invalid_argument("sieve edge " + std::to_string(s.edges_m[k]) + " m must be >= 0");
    if (k && !(s.edges_m[k] > s.edges_m[k - 1]))
      throw std::invalid_argument("sieve edges must increase strictly: " + mm(s.edges_m[k - 1]) +
                                  " mm then " + mm(s.edges_m[k]) + " mm");
  }
}

SieveClasses parse_sieve_mm(const std::string& text) {
  SieveClasses s;
  s.edges_m.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (item.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument("");
      s.edges_m.push_back(v * 1e-3);
    } catch (const std::exception&) {
      throw std::invalid_argument("sieve classes '" + text + "': '" + item +
                                  "' is not a number (expected mm edges like 0,10,20,30,40)");
    }
  }
  validate(s);
  return s;
}

namespace {

// Centred, counter-clockwise (y up), rotated so the long side of its minimum-area rectangle
// lies along x. `y_down`: the outline is in an image frame and is flipped to y up first.
Outline canonical_frame(const Outline& o, bool y_down) {
  Outline p = o;
  if (y_down) p.col(1) = -p.col(1);
  p = counter_clockwise(p);
  const Eigen::Vector2d c = centroid(p);
  p.rowwise() -= c.transpose();
  const BoundingRect r = min_area_rect(p);
  const double ca = std::cos(-r.angle_rad), sa = std::sin(-r.angle_rad);
  Outline q(p.rows(), 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    q.row(i) << ca * p(i, 0) - sa * p(i, 1), sa * p(i, 0) + ca * p(i, 1);
  return q;
}

// Extent along y of the outline over `bins` equal slices of its x range, normalised to the
// largest (the width profile of a plan outline, the height profile of a side silhouette).
std::vector<double> y_profile(const Outline& o, int bins) {
  const double x0 = o.col(0).minCoeff(), x1 = o.col(0).maxCoeff();
  std::vector<double> lo(bins, std::numeric_limits<double>::infinity()), hi(bins, -lo[0]);
  const Outline d = resample_arc_length(o, 8 * bins);
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    const int b = std::clamp(static_cast<int>((d(i, 0) - x0) / (x1 - x0) * bins), 0, bins - 1);
    lo[b] = std::min(lo[b], d(i, 1));
    hi[b] = std::max(hi[b], d(i, 1));
  }
  std::vector<double> w(bins, 0);
  double m = 0;
  for (int b = 0; b < bins; ++b) m = std::max(m, w[b] = hi[b] > lo[b] ? hi[b] - lo[b] : 0);
  for (double& v : w) v /= m > 0 ? m : 1;
  return w;
}

core::OutlineMm to_mm(const Outline& o) {
  core::OutlineMm points(static_cast<std::size_t>(o.rows()));
  for (Eigen::Index i = 0; i < o.rows(); ++i) points[i] = {o(i, 0) * 1e3, o(i, 1) * 1e3};
  return points;
}

// The side silhouette in the plan's frame: long axis along x, mirrored along x when its height
// profile matches the plan's width profile better so (a cone's taper on the same side).
Outline side_in_plan_frame(const Outline& side_image, const Outline& plan) {
  Outline side = canonical_frame(side_image, true);
  constexpr int kBins = 16;
  const std::vector<double> w = y_profile(plan, kBins), h = y_profile(side, kBins);
  double same = 0, mirrored = 0;
  for (int b = 0; b < kBins; ++b) {
    same += std::pow(w[b] - h[b], 2);
    mirrored += std::pow(w[b] - h[kBins - 1 - b], 2);
  }
  if (mirrored < same) {
    side.col(0) = -side.col(0);
    side = counter_clockwise(side);
  }
  return resample_arc_length(side, 64);
}

double span_distance(const LibraryParticle& a, const LibraryParticle& b) {
  auto f = [](double v) { return std::isfinite(v) ? v : 0.0; };
  return std::sqrt(std::pow(a.elongation - b.elongation, 2) +
                   std::pow(f(a.flatness) - f(b.flatness), 2) +
                   std::pow(a.roundness - b.roundness, 2));
}

}  // namespace

std::vector<int> choose_representatives(const std::vector<const LibraryParticle*>& members, int n,
                                        std::vector<double>* weight) {
  std::vector<int> chosen;
  if (weight) weight->clear();
  if (members.empty() || n <= 0) return chosen;
  LibraryParticle mean;
  mean.elongation = mean.flatness = mean.roundness = 0;
  for (const auto* p : members) {
    mean.elongation += p->elongation / members.size();
    mean.flatness += (std::isfinite(p->flatness) ? p->flatness : 0.0) / members.size();
    mean.roundness += p->roundness / members.size();
  }
  std::vector<double> nearest(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) nearest[i] = span_distance(*members[i], mean);
  chosen.push_back(
      static_cast<int>(std::min_element(nearest.begin(), nearest.end()) - nearest.begin()));
  for (std::size_t i = 0; i < members.size(); ++i)
    nearest[i] = span_distance(*members[i], *members[chosen[0]]);
  while (static_cast<int>(chosen.size()) < std::min<int>(n, static_cast<int>(members.size()))) {
    const int far =
        static_cast<int>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    if (!(nearest[far] > 0)) break;  // the rest coincide with a chosen one
    chosen.push_back(far);
    for (std::size_t i = 0; i < members.size(); ++i)
      nearest[i] = std::min(nearest[i], span_distance(*members[i], *members[far]));
  }
  if (weight) {
    weight->assign(chosen.size(), 0);
    for (const auto* p : members) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < chosen.size(); ++k)
        if (span_distance(*p, *members[chosen[k]]) < span_distance(*p, *members[chosen[best]]))
          best = k;
      (*weight)[best] += 1.0 / members.size();
    }
  }
  return chosen;
}

Library build_library(const std::vector<LibraryParticle>& ps, const SieveClasses& sieve,
                      int n_outlines) {
  validate(sieve);
  Library lib;
  for (double e : sieve.edges_m) lib.sieve_edges_mm.push_back(e * 1e3);
  lib.n_particles = static_cast<int>(ps.size());
  std::map<std::pair<int, int>, std::vector<const LibraryParticle*>> cells;
  std::map<int, int> per_size;
  lib.thickness_known = !ps.empty();
  for (const auto& p : ps) {
    cells[{p.size_class == -2 ? 1000 : (p.size_class == -1 ? 999 : p.size_class),
           static_cast<int>(p.shape)}]
        .push_back(&p);
    ++per_size[p.size_class];
    lib.shape_ratio[static_cast<int>(p.shape)] += 1;
    if (!std::isfinite(p.thickness_m)) lib.thickness_known = false;
  }
  if (!ps.empty())
    for (double& r : lib.shape_ratio) r /= ps.size();
  if (!lib.thickness_known)
    lib.notes.push_back(
        "thickness unknown for some particles: sheets cannot be told apart from the class their "
        "plan outline resembles; their share is in those classes");
  for (const auto& cell : cells) {
    const auto& key = cell.first;
    const auto& members = cell.second;  // a named reference: lambdas below capture it
    LibraryEntry e;
    const int sc = members.front()->size_class;
    e.size_class = sieve.name(sc);
    e.shape = static_cast<ShapeClass>(key.second);
    e.count = static_cast<int>(members.size());
    e.fraction_of_size_class = double(e.count) / per_size[sc];
    e.fraction_of_all = double(e.count) / ps.size();
    auto mean = [&](double LibraryParticle::*f) {
      double s = 0;
      for (const auto* p : members) s += p->*f;
      return s / members.size();
    };
    e.mean_L_mm = mean(&LibraryParticle::length_m) * 1e3;
    e.mean_I_mm = mean(&LibraryParticle::width_m) * 1e3;
    e.mean_S_mm = mean(&LibraryParticle::thickness_m) * 1e3;
    e.mean_elongation = mean(&LibraryParticle::elongation);
    e.mean_flatness = mean(&LibraryParticle::flatness);
    e.mean_circularity = mean(&LibraryParticle::circularity);
    e.mean_solidity = mean(&LibraryParticle::solidity);
    e.mean_roundness = mean(&LibraryParticle::roundness);
    e.mean_angularity = mean(&LibraryParticle::angularity);
    e.mean_rectangularity = mean(&LibraryParticle::rectangularity);
    std::vector<double> weight;
    const std::vector<int> chosen = choose_representatives(members, n_outlines, &weight);
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const LibraryParticle& p = *members[static_cast<std::size_t>(chosen[k])];
      if (p.outline_m.rows() < 3 || !(area(p.outline_m) > 0)) continue;
      const FourierFit fit = fit_fourier_outline(canonical_frame(p.outline_m, false));
      const Outline plan = resample_arc_length(fit.outline, 64);
      core::Representative r;
      r.photo = p.photo;
      r.particle_id = p.id;
      r.harmonics = fit.harmonics;
      r.weight = weight[k];
      r.L_mm = p.length_m * 1e3;
      r.I_mm = p.width_m * 1e3;
      r.S_mm = p.thickness_m * 1e3;
      r.plan_mm = to_mm(plan);
      if (p.side_outline_m.rows() >= 3 && area(p.side_outline_m) > 0)
        r.side_mm = to_mm(side_in_plan_frame(p.side_outline_m, plan));
      e.outlines_mm.push_back(r.plan_mm);
      e.representatives.push_back(std::move(r));
    }
    // Weights of the representatives kept (an outline-less one is skipped) sum to 1.
    double sum = 0;
    for (const auto& r : e.representatives) sum += r.weight;
    for (auto& r : e.representatives) r.weight = sum > 0 ? r.weight / sum : 0;
    lib.entries.push_back(std::move(e));
  }
  return lib;
}

}  // namespace shape

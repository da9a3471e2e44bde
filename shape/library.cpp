#include "shape/library.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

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

Outline canonical_outline(const Outline& o, int n) {
  Outline p = counter_clockwise(o);
  const Eigen::Vector2d c = centroid(p);
  p.rowwise() -= c.transpose();
  const BoundingRect r = min_area_rect(p);
  const double ca = std::cos(-r.angle_rad), sa = std::sin(-r.angle_rad);
  Outline q(p.rows(), 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    q.row(i) << ca * p(i, 0) - sa * p(i, 1), sa * p(i, 0) + ca * p(i, 1);
  return resample_arc_length(q, n);
}

}  // namespace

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
    std::vector<std::pair<double, const LibraryParticle*>> near;
    for (const auto* p : members) {
      const double d = std::pow(p->elongation - e.mean_elongation, 2) +
                       std::pow(p->rectangularity - e.mean_rectangularity, 2) +
                       std::pow(p->roundness - e.mean_roundness, 2);
      near.push_back({d, p});
    }
    std::stable_sort(near.begin(), near.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (int k = 0; k < n_outlines && k < static_cast<int>(near.size()); ++k)
      if (near[k].second->outline_m.rows() >= 3) {
        const Outline o = canonical_outline(near[k].second->outline_m, 64);
        core::OutlineMm points(static_cast<std::size_t>(o.rows()));
        for (Eigen::Index i = 0; i < o.rows(); ++i) points[i] = {o(i, 0) * 1e3, o(i, 1) * 1e3};
        e.outlines_mm.push_back(std::move(points));
      }
    lib.entries.push_back(std::move(e));
  }
  return lib;
}

}  // namespace shape

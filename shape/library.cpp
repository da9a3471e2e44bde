#include "shape/library.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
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
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::string SieveClasses::name(int k) const {
  if (k == -2) return "unscaled";
  if (k < 0 || k + 1 >= static_cast<int>(edges_m.size()))
    return "over " + mm(edges_m.back()) + " mm";
  return mm(edges_m[k]) + "-" + mm(edges_m[k + 1]) + " mm";
}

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
  lib.sieve_edges_m = sieve.edges_m;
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
    e.mean_length_m = mean(&LibraryParticle::length_m);
    e.mean_width_m = mean(&LibraryParticle::width_m);
    e.mean_thickness_m = mean(&LibraryParticle::thickness_m);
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
      if (near[k].second->outline_m.rows() >= 3)
        e.outlines_m.push_back(canonical_outline(near[k].second->outline_m, 64));
    lib.entries.push_back(std::move(e));
  }
  return lib;
}

namespace {
nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
double get_num(const nlohmann::json& j) { return j.is_null() ? kNaN : j.get<double>(); }
}  // namespace

std::string library_to_json(const Library& lib) {
  using nlohmann::json;
  json j;
  j["schema"] = "gangue.shape.library/1";
  j["units"] = {{"length", "mm"}, {"ratios", "number fraction"}};
  j["sieve_edges_mm"] = json::array();
  for (double e : lib.sieve_edges_m) j["sieve_edges_mm"].push_back(e * 1e3);
  j["size_measure"] = "intermediate dimension I (minimum Feret width)";
  j["n_particles"] = lib.n_particles;
  j["thickness_known"] = lib.thickness_known;
  j["shape_ratio_order"] = {"ellipsoid", "cone", "sheet", "prism", "cylinder"};
  j["shape_ratio"] = json::array();
  for (double r : lib.shape_ratio) j["shape_ratio"].push_back(r);
  j["classes"] = json::array();
  for (const auto& e : lib.entries) {
    json c;
    c["size_class"] = e.size_class;
    c["shape"] = to_string(e.shape);
    c["count"] = e.count;
    c["fraction_of_size_class"] = e.fraction_of_size_class;
    c["fraction_of_all"] = e.fraction_of_all;
    c["mean_L_mm"] = num(e.mean_length_m * 1e3);
    c["mean_I_mm"] = num(e.mean_width_m * 1e3);
    c["mean_S_mm"] = num(e.mean_thickness_m * 1e3);
    c["mean_indices"] = {
        {"elongation_I_L", num(e.mean_elongation)},    {"flatness_S_I", num(e.mean_flatness)},
        {"circularity", num(e.mean_circularity)},      {"solidity", num(e.mean_solidity)},
        {"roundness", num(e.mean_roundness)},          {"angularity", num(e.mean_angularity)},
        {"rectangularity", num(e.mean_rectangularity)}};
    c["outlines_mm"] = json::array();
    for (const Outline& o : e.outlines_m) {
      json poly = json::array();
      for (Eigen::Index i = 0; i < o.rows(); ++i) poly.push_back({o(i, 0) * 1e3, o(i, 1) * 1e3});
      c["outlines_mm"].push_back(poly);
    }
    j["classes"].push_back(c);
  }
  j["notes"] = lib.notes;
  return j.dump(1) + "\n";
}

Library library_from_json(const std::string& text) {
  using nlohmann::json;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("library.json: not valid JSON: ") + e.what());
  }
  if (j.value("schema", "") != "gangue.shape.library/1")
    throw std::invalid_argument("library.json: schema is not gangue.shape.library/1");
  try {
    Library lib;
    for (double e : j.at("sieve_edges_mm")) lib.sieve_edges_m.push_back(e * 1e-3);
    lib.n_particles = j.at("n_particles").get<int>();
    lib.thickness_known = j.at("thickness_known").get<bool>();
    for (int k = 0; k < kNumShapeClasses; ++k)
      lib.shape_ratio[k] = j.at("shape_ratio").at(k).get<double>();
    for (const auto& c : j.at("classes")) {
      LibraryEntry e;
      e.size_class = c.at("size_class").get<std::string>();
      e.shape = shape_class_from_string(c.at("shape").get<std::string>());
      e.count = c.at("count").get<int>();
      e.fraction_of_size_class = c.at("fraction_of_size_class").get<double>();
      e.fraction_of_all = c.at("fraction_of_all").get<double>();
      e.mean_length_m = get_num(c.at("mean_L_mm")) * 1e-3;
      e.mean_width_m = get_num(c.at("mean_I_mm")) * 1e-3;
      e.mean_thickness_m = get_num(c.at("mean_S_mm")) * 1e-3;
      const auto& mi = c.at("mean_indices");
      e.mean_elongation = get_num(mi.at("elongation_I_L"));
      e.mean_flatness = get_num(mi.at("flatness_S_I"));
      e.mean_circularity = get_num(mi.at("circularity"));
      e.mean_solidity = get_num(mi.at("solidity"));
      e.mean_roundness = get_num(mi.at("roundness"));
      e.mean_angularity = get_num(mi.at("angularity"));
      e.mean_rectangularity = get_num(mi.at("rectangularity"));
      for (const auto& poly : c.at("outlines_mm")) {
        Outline o(static_cast<Eigen::Index>(poly.size()), 2);
        for (std::size_t i = 0; i < poly.size(); ++i)
          o.row(static_cast<Eigen::Index>(i)) << poly[i][0].get<double>() * 1e-3,
              poly[i][1].get<double>() * 1e-3;
        e.outlines_m.push_back(o);
      }
      lib.entries.push_back(std::move(e));
    }
    for (const auto& n : j.at("notes")) lib.notes.push_back(n.get<std::string>());
    return lib;
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("library.json: missing or malformed field: ") +
                                e.what());
  }
}

}  // namespace shape

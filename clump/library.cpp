#include "clump/library.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

namespace clump {
namespace {

using json = nlohmann::json;

std::optional<ShapeClass> as_class(const json& v) {
  if (!v.is_string()) return std::nullopt;
  try {
    return parse_shape_class(v.get<std::string>());
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

std::optional<double> num(const json& o, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (o.contains(k) && o.at(k).is_number()) return o.at(k).get<double>();
  return std::nullopt;
}

bool dims(const json& o, double& L, double& I, double& S) {
  for (const char* k : {"mean_dimensions_mm", "dimensions_mm", "mean_dims_mm", "dims_mm"}) {
    if (!o.contains(k)) continue;
    const json& d = o.at(k);
    if (d.is_array() && d.size() == 3 && d[0].is_number()) {
      L = d[0].get<double>(), I = d[1].get<double>(), S = d[2].get<double>();
      return true;
    }
    if (d.is_object()) {
      auto l = num(d, {"L", "l", "length"}), i = num(d, {"I", "i", "width"}),
           s = num(d, {"S", "s", "thickness"});
      if (l && i && s) {
        L = *l, I = *i, S = *s;
        return true;
      }
    }
  }
  auto l = num(o, {"L_mm", "mean_L_mm", "L"}), i = num(o, {"I_mm", "mean_I_mm", "I"}),
       s = num(o, {"S_mm", "mean_S_mm", "S"});
  if (l && i && s) {
    L = *l, I = *i, S = *s;
    return true;
  }
  return false;
}

/// Typical S/I of a class when no side view or thickness measured it (plan views only).
double default_flatness(ShapeClass c) {
  switch (c) {
    case ShapeClass::kSheet: return 0.3;
    case ShapeClass::kCylinder: return 1.0;
    default: return 0.75;
  }
}

/// Scale-free dimensions from the measured indices (unscaled photos, or no thickness): L is
/// set to kUnscaledLength_mm, I = elongation L, S = flatness I. The DEM factory rescales
/// templates to the grading anyway, so only the proportions matter there.
constexpr double kUnscaledLength_mm = 10.0;
bool dims_from_indices(const json& o, ShapeClass cls, double& L, double& I, double& S) {
  if (!o.contains("mean_indices") || !o.at("mean_indices").is_object()) return false;
  const json& m = o.at("mean_indices");
  auto elong = num(m, {"elongation_I_L"});
  if (!elong || !(*elong > 0)) return false;
  auto flat = num(m, {"flatness_S_I"});
  // Known L and I (scaled photo) but no thickness: keep them, derive S.
  auto l = num(o, {"mean_L_mm", "L_mm"}), i = num(o, {"mean_I_mm", "I_mm"});
  L = l ? *l : kUnscaledLength_mm;
  I = i ? *i : L * *elong;
  S = I * (flat && *flat > 0 ? *flat : default_flatness(cls));
  return true;
}

std::string size_label(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array() && v.size() == 2 && v[0].is_number())
    return std::to_string(int(v[0].get<double>())) + "-" + std::to_string(int(v[1].get<double>()));
  return v.dump();
}

Eigen::MatrixX2d outline(const json& o) {
  Eigen::MatrixX2d P;
  if (o.is_array()) {
    P.resize(o.size(), 2);
    for (std::size_t i = 0; i < o.size(); ++i)
      P.row(i) << o[i].at(0).get<double>(), o[i].at(1).get<double>();
  } else if (o.is_object() && o.contains("x") && o.contains("y")) {
    const json &x = o.at("x"), &y = o.at("y");
    P.resize(std::min(x.size(), y.size()), 2);
    for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) << x[i].get<double>(), y[i].get<double>();
  } else if (o.is_object() && o.contains("points_mm")) {
    return outline(o.at("points_mm"));
  }
  return P;
}

void walk(const json& node, const std::string& key, std::string size,
          std::vector<LibraryEntry>& out, const std::string& where) {
  if (node.is_array()) {
    for (const json& c : node) walk(c, key, size, out, where);
    return;
  }
  if (!node.is_object()) return;
  for (const char* k : {"size_class", "size_class_mm", "sieve_class", "size"})
    if (node.contains(k) && !node.at(k).is_object()) {
      size = size_label(node.at(k));
      break;
    }
  std::optional<ShapeClass> cls;
  for (const char* k : {"shape_class", "class", "shape"})
    if (node.contains(k) && (cls = as_class(node.at(k)))) break;
  if (!cls) cls = as_class(json(key));
  double L, I, S;
  if (cls && (dims(node, L, I, S) || dims_from_indices(node, *cls, L, I, S))) {
    LibraryEntry e;
    e.shape = *cls;
    e.size_class = size.empty() ? "all" : size;
    double d[3] = {L, I, S};
    std::sort(d, d + 3, std::greater<double>());
    e.L_mm = d[0], e.I_mm = d[1], e.S_mm = d[2];
    if (!(e.S_mm > 0) || !std::isfinite(e.L_mm))
      throw std::invalid_argument(where + ": " + to_string(e.shape) + " in size class " +
                                  e.size_class + ": dimensions must be > 0 mm");
    if (auto c = num(node, {"count", "n", "number"})) e.count = int(*c);
    if (auto r = num(node, {"ratio", "number_ratio", "fraction"})) e.ratio = *r;
    for (const char* k : {"representative_outlines", "outlines", "representative_outlines_mm"})
      if (node.contains(k) && node.at(k).is_array())
        for (const json& o : node.at(k)) {
          Eigen::MatrixX2d P = outline(o);
          if (P.rows() >= 3) e.outlines_mm.push_back(P);
        }
    const bool explicit_zero = (node.contains("count") && e.count == 0);
    if (!explicit_zero) out.push_back(std::move(e));
    return;
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string child_key = it.key();
    std::string child_size = size;
    if (!cls && !as_class(json(child_key)) && it->is_object() && size.empty() &&
        child_key.find_first_of("0123456789") != std::string::npos)
      child_size = child_key;  // {"10-20": {...}} keyed by size class
    walk(*it, child_key, child_size, out, where);
  }
}

}  // namespace

std::vector<LibraryEntry> read_shape_library(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the shape library");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
  std::vector<LibraryEntry> out;
  walk(j, "", "", out, file.string());
  if (out.empty())
    throw std::invalid_argument(
        file.string() +
        ": no (size class, shape class, mean dimensions) entry found; see clump/README.md");
  return out;
}

}  // namespace clump

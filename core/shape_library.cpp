#include "core/shape_library.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/json_file.hpp"

namespace core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kSchema = "gangue.shape.library/1";

std::string mm(double m) {
  std::ostringstream o;
  o << std::lround(m * 1e4) / 10.0;
  return o.str();
}

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
double get_num(const nlohmann::json& j) { return j.is_null() ? kNaN : j.get<double>(); }

nlohmann::json outline_to_json(const OutlineMm& o) {
  nlohmann::json poly = nlohmann::json::array();
  for (const auto& p : o) poly.push_back({p[0], p[1]});
  return poly;
}
OutlineMm outline_from_json(const nlohmann::json& poly) {
  OutlineMm o;
  for (const auto& p : poly) o.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
  return o;
}

}  // namespace

std::string sieve_class_name(const std::vector<double>& edges_m, int k) {
  if (k == -2) return "unscaled";
  if (edges_m.empty()) return "over 0 mm";
  if (k < 0 || k + 1 >= static_cast<int>(edges_m.size()))
    return "over " + mm(edges_m.back()) + " mm";
  return mm(edges_m[k]) + "-" + mm(edges_m[k + 1]) + " mm";
}

std::vector<double> ShapeLibrary::sieve_edges_m() const {
  std::vector<double> m;
  for (double e : sieve_edges_mm) m.push_back(e * 1e-3);
  return m;
}

int ShapeLibrary::size_index(const LibraryEntry& e) const {
  const std::vector<double> edges = sieve_edges_m();
  for (int k = 0; k + 1 < static_cast<int>(edges.size()); ++k)
    if (e.size_class == sieve_class_name(edges, k)) return k;
  if (!edges.empty() && e.size_class == sieve_class_name(edges, -1)) return -1;
  return -2;
}

std::string library_to_json(const ShapeLibrary& lib) {
  using nlohmann::json;
  json j;
  j["schema"] = kSchema;
  j["units"] = {{"length", "mm"}, {"ratios", "number fraction"}};
  j["sieve_edges_mm"] = json::array();
  for (double e : lib.sieve_edges_mm) j["sieve_edges_mm"].push_back(e);
  j["size_measure"] = "intermediate dimension I (minimum Feret width)";
  j["n_particles"] = lib.n_particles;
  j["thickness_known"] = lib.thickness_known;
  j["shape_ratio_order"] = json::array();
  for (ShapeClass c : kShapeClasses) j["shape_ratio_order"].push_back(to_string(c));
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
    c["mean_L_mm"] = num(e.mean_L_mm);
    c["mean_I_mm"] = num(e.mean_I_mm);
    c["mean_S_mm"] = num(e.mean_S_mm);
    c["mean_indices"] = {
        {"elongation_I_L", num(e.mean_elongation)},    {"flatness_S_I", num(e.mean_flatness)},
        {"circularity", num(e.mean_circularity)},      {"solidity", num(e.mean_solidity)},
        {"roundness", num(e.mean_roundness)},          {"angularity", num(e.mean_angularity)},
        {"rectangularity", num(e.mean_rectangularity)}};
    c["outlines_mm"] = json::array();
    for (const OutlineMm& o : e.outlines_mm) c["outlines_mm"].push_back(outline_to_json(o));
    c["representatives"] = json::array();
    for (const Representative& r : e.representatives) {
      c["representatives"].push_back({{"photo", r.photo},
                                      {"particle_id", r.particle_id},
                                      {"harmonics", r.harmonics},
                                      {"weight", r.weight},
                                      {"L_mm", num(r.L_mm)},
                                      {"I_mm", num(r.I_mm)},
                                      {"S_mm", num(r.S_mm)},
                                      {"plan_mm", outline_to_json(r.plan_mm)},
                                      {"side_mm", outline_to_json(r.side_mm)}});
    }
    j["classes"].push_back(c);
  }
  j["notes"] = lib.notes;
  return j.dump(1) + "\n";
}

namespace {

ShapeLibrary from_json(const nlohmann::json& j, const std::string& w) {
  using nlohmann::json;
  if (!j.is_object() || j.value("schema", "") != kSchema)
    throw std::invalid_argument(w + ": schema is not " + std::string(kSchema) +
                                " (write it with gangue shape)");
  std::string field;  // the field being read, for the message
  try {
    ShapeLibrary lib;
    field = "sieve_edges_mm";
    for (double e : j.at(field)) lib.sieve_edges_mm.push_back(e);
    field = "n_particles";
    lib.n_particles = j.at(field).get<int>();
    field = "thickness_known";
    lib.thickness_known = j.at(field).get<bool>();
    field = "shape_ratio";
    if (j.at(field).size() != kNumShapeClasses)
      throw std::invalid_argument(w + ": shape_ratio has " + std::to_string(j.at(field).size()) +
                                  " entries; expected " + std::to_string(kNumShapeClasses) + " (" +
                                  shape_class_list() + ")");
    for (int k = 0; k < kNumShapeClasses; ++k) lib.shape_ratio[k] = j.at(field).at(k).get<double>();
    std::size_t n = 0;
    for (const auto& c : j.at("classes")) {
      field = "classes[" + std::to_string(n++) + "]";
      LibraryEntry e;
      e.size_class = c.at("size_class").get<std::string>();
      try {
        e.shape = parse_shape_class(c.at("shape").get<std::string>());
      } catch (const std::invalid_argument& ex) {
        throw std::invalid_argument(w + ": " + field + ".shape: " + ex.what());
      }
      e.count = c.at("count").get<int>();
      e.fraction_of_size_class = c.at("fraction_of_size_class").get<double>();
      e.fraction_of_all = c.at("fraction_of_all").get<double>();
      e.mean_L_mm = get_num(c.at("mean_L_mm"));
      e.mean_I_mm = get_num(c.at("mean_I_mm"));
      e.mean_S_mm = get_num(c.at("mean_S_mm"));
      const auto& mi = c.at("mean_indices");
      e.mean_elongation = get_num(mi.at("elongation_I_L"));
      e.mean_flatness = get_num(mi.at("flatness_S_I"));
      e.mean_circularity = get_num(mi.at("circularity"));
      e.mean_solidity = get_num(mi.at("solidity"));
      e.mean_roundness = get_num(mi.at("roundness"));
      e.mean_angularity = get_num(mi.at("angularity"));
      e.mean_rectangularity = get_num(mi.at("rectangularity"));
      for (const auto& poly : c.at("outlines_mm")) e.outlines_mm.push_back(outline_from_json(poly));
      if (c.contains("representatives")) {
        std::size_t k = 0;
        for (const auto& rj : c.at("representatives")) {
          field =
              "classes[" + std::to_string(n - 1) + "].representatives[" + std::to_string(k++) + "]";
          Representative r;
          r.photo = rj.at("photo").get<std::string>();
          r.particle_id = rj.at("particle_id").get<int>();
          r.harmonics = rj.at("harmonics").get<int>();
          r.weight = rj.at("weight").get<double>();
          r.L_mm = get_num(rj.at("L_mm"));
          r.I_mm = get_num(rj.at("I_mm"));
          r.S_mm = get_num(rj.at("S_mm"));
          r.plan_mm = outline_from_json(rj.at("plan_mm"));
          r.side_mm = outline_from_json(rj.at("side_mm"));
          if (r.plan_mm.size() < 3 || !(r.weight > 0) ||
              (!r.side_mm.empty() && r.side_mm.size() < 3))
            throw std::invalid_argument(w + ": " + field +
                                        ": needs a plan outline of >= 3 points, a weight > 0 "
                                        "and a side outline of >= 3 points or none");
          e.representatives.push_back(std::move(r));
        }
      }
      lib.entries.push_back(std::move(e));
    }
    field = "notes";
    for (const auto& n : j.at(field)) lib.notes.push_back(n.get<std::string>());
    return lib;
  } catch (const json::exception& e) {
    throw std::invalid_argument(w + ": missing or malformed field " + field + ": " + e.what());
  }
}

}  // namespace

ShapeLibrary library_from_json(const std::string& text, std::string_view where) {
  const std::string w(where);
  return from_json(parse_json(text, w), w);
}

ShapeLibrary read_library(const std::filesystem::path& file) {
  return from_json(read_json_file(file, "the shape library"), file.string());
}

}  // namespace core

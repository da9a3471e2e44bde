#include "core/template_library.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/json_file.hpp"

namespace core {
namespace {

constexpr const char* kSchema = "gangue.clump.templates/1";

TemplateLibrary from_json(const nlohmann::json& j, const std::string& w) {
  if (!j.is_object() || j.value("schema", "") != kSchema)
    throw std::invalid_argument(w + ": schema is not " + std::string(kSchema) +
                                " (write it with gangue clump --library)");
  std::string field = "library";
  try {
    TemplateLibrary t;
    t.library = j.value("library", "");
    field = "shape_ratio";
    const auto& r = j.at(field);
    if (!r.is_array() || r.size() != kNumShapeClasses)
      throw std::invalid_argument(w + ": shape_ratio: expected " +
                                  std::to_string(kNumShapeClasses) + " numbers (" +
                                  shape_class_list() + ")");
    for (int k = 0; k < kNumShapeClasses; ++k) t.shape_ratio[k] = r.at(k).get<double>();
    std::size_t n = 0;
    for (const auto& c : j.at("cells")) {
      field = "cells[" + std::to_string(n++) + "]";
      TemplateCell cell;
      cell.size_class = c.at("size_class").get<std::string>();
      const auto& s = c.at("sieve_mm");
      cell.sieve_lo_mm = s.at(0).get<double>();
      cell.sieve_hi_mm = s.at(1).get<double>();
      try {
        cell.shape = parse_shape_class(c.at("shape").get<std::string>());
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(w + ": " + field + ".shape: " + e.what());
      }
      cell.count = c.at("count").get<int>();
      cell.fraction_of_size_class = c.at("fraction_of_size_class").get<double>();
      cell.elongation = c.at("elongation").get<double>();
      cell.flatness = c.at("flatness").get<double>();
      if (!(cell.count >= 0))
        throw std::invalid_argument(w + ": " + field + ".count = " + std::to_string(cell.count) +
                                    "; must be >= 0");
      std::size_t m = 0;
      for (const auto& e : c.at("templates")) {
        const std::string tf = field + ".templates[" + std::to_string(m++) + "]";
        TemplateEntry te;
        te.file = e.at("file").get<std::string>();
        te.weight = e.at("weight").get<double>();
        if (!(te.weight > 0) || !std::isfinite(te.weight))
          throw std::invalid_argument(w + ": " + tf + ".weight = " + std::to_string(te.weight) +
                                      "; weights must be > 0");
        const auto& src = e.at("source");
        te.kind = src.at("kind").get<std::string>();
        te.photo = src.value("photo", "");
        te.particle_id = src.value("particle_id", -1);
        te.harmonics = src.value("harmonics", 0);
        const auto& met = e.at("metrics");
        te.n_spheres = met.at("n_spheres").get<int>();
        te.iou = met.at("iou").get<double>();
        cell.templates.push_back(std::move(te));
      }
      t.cells.push_back(std::move(cell));
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(w + ": missing or malformed field " + field + ": " + e.what());
  }
}

}  // namespace

std::string template_library_to_json(const TemplateLibrary& t) {
  nlohmann::ordered_json j;
  j["schema"] = kSchema;
  j["library"] = t.library;
  j["shape_ratio_order"] = nlohmann::ordered_json::array();
  for (ShapeClass c : kShapeClasses) j["shape_ratio_order"].push_back(to_string(c));
  j["shape_ratio"] = t.shape_ratio;
  j["cells"] = nlohmann::ordered_json::array();
  for (const TemplateCell& c : t.cells) {
    nlohmann::ordered_json cj;
    cj["size_class"] = c.size_class;
    cj["sieve_mm"] = {c.sieve_lo_mm, c.sieve_hi_mm};
    cj["shape"] = to_string(c.shape);
    cj["count"] = c.count;
    cj["fraction_of_size_class"] = c.fraction_of_size_class;
    cj["elongation"] = c.elongation;
    cj["flatness"] = c.flatness;
    cj["templates"] = nlohmann::ordered_json::array();
    for (const TemplateEntry& e : c.templates) {
      nlohmann::ordered_json src = {{"kind", e.kind}};
      if (!e.photo.empty()) src["photo"] = e.photo;
      if (e.particle_id >= 0) src["particle_id"] = e.particle_id;
      if (e.harmonics > 0) src["harmonics"] = e.harmonics;
      cj["templates"].push_back({{"file", e.file},
                                 {"weight", e.weight},
                                 {"source", src},
                                 {"metrics", {{"n_spheres", e.n_spheres}, {"iou", e.iou}}}});
    }
    j["cells"].push_back(cj);
  }
  return j.dump(2) + "\n";
}

TemplateLibrary template_library_from_json(const std::string& text, std::string_view where) {
  const std::string w(where);
  return from_json(parse_json(text, w), w);
}

TemplateLibrary read_template_library(const std::filesystem::path& file) {
  return from_json(read_json_file(file, "the template library"), file.string());
}

}  // namespace core

#include "core/clump_template.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/json_file.hpp"
#include "core/units.hpp"

namespace core {
namespace {

using ojson = nlohmann::ordered_json;

ojson vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }
ojson mat(const Mat3d& m) {
  ojson j = ojson::array();
  for (int r = 0; r < 3; ++r) j.push_back({m[r][0], m[r][1], m[r][2]});
  return j;
}

/// Reading with the field's path in every message.
struct Reader {
  std::string where;
  double unit = 1.0;  // metres per file length unit

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw std::invalid_argument(where + ": " + field + ": " + why);
  }
  const nlohmann::json& need(const nlohmann::json& o, const std::string& path,
                             const char* key) const {
    if (!o.is_object() || !o.contains(key))
      throw std::invalid_argument(where + ": missing field '" + path + key + "'");
    return o.at(key);
  }
  double number(const nlohmann::json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "expected a number, got " + v.dump());
    return v.get<double>();
  }
  Vec3d vec3(const nlohmann::json& v, const std::string& field, double scale) const {
    if (!v.is_array() || v.size() != 3) fail(field, "expected [x, y, z], got " + v.dump());
    Vec3d out;
    for (int k = 0; k < 3; ++k) out[k] = number(v[k], field) * scale;
    return out;
  }
  Mat3d mat3(const nlohmann::json& v, const std::string& field, double scale) const {
    if (!v.is_array() || v.size() != 3) fail(field, "expected 3 rows of 3 numbers");
    Mat3d out;
    for (int r = 0; r < 3; ++r) out[r] = vec3(v[r], field, scale);
    return out;
  }
  double number_or(const nlohmann::json& o, const char* key, double fallback,
                   const std::string& path) const {
    return o.contains(key) ? number(o.at(key), path + key) : fallback;
  }
  std::string string_or(const nlohmann::json& o, const char* key, const std::string& fallback,
                        const std::string& path) const {
    if (!o.contains(key)) return fallback;
    if (!o.at(key).is_string()) fail(path + key, "expected a string, got " + o.at(key).dump());
    return o.at(key).get<std::string>();
  }
};

}  // namespace

std::string template_to_json(const ClumpTemplateRecord& t) {
  ojson j;
  j["format"] = "gangue-clump-template";
  j["version"] = 1;
  j["name"] = t.name;
  j["length_unit"] = "m";
  ojson spheres = ojson::array();
  for (const TemplateSphere& s : t.spheres)
    spheres.push_back({{"center", vec(s.center)}, {"radius", s.radius}});
  j["spheres"] = spheres;
  if (t.mass) {
    const TemplateMassProperties& m = *t.mass;
    j["mass_properties"] = {{"density", m.density},
                            {"volume", m.volume},
                            {"mass", m.mass},
                            {"center_of_mass", vec(m.center_of_mass)},
                            {"inertia", mat(m.inertia)},
                            {"principal_moments", vec(m.principal_moments)},
                            {"principal_axes_columns", mat(m.principal_axes)},
                            {"from", "source surface, divergence theorem (Eberly 2009)"}};
  }
  if (t.metrics) {
    const TemplateMetrics& q = *t.metrics;
    j["metrics"] = {{"definitions", "clump/README.md#metrics; distances / d_eq"},
                    {"n_spheres", q.n_spheres},
                    {"r_min_m", q.r_min_m},
                    {"r_max_m", q.r_max_m},
                    {"r_min_over_r_max", q.r_min_m / q.r_max_m},
                    {"d_eq_m", q.d_eq_m},
                    {"volume_ratio", q.volume_ratio},
                    {"iou", q.iou},
                    {"spill", q.spill},
                    {"uncovered", q.uncovered},
                    {"voxel_error", q.voxel_error},
                    {"voxel_resolution", q.voxel_resolution},
                    {"mean_dev_mesh_to_clump", q.mean_dev_mesh_to_clump},
                    {"max_dev_mesh_to_clump", q.max_dev_mesh_to_clump},
                    {"mean_dev_clump_to_mesh", q.mean_dev_clump_to_mesh},
                    {"max_dev_clump_to_mesh", q.max_dev_clump_to_mesh},
                    {"hausdorff", q.hausdorff},
                    {"inertia_error_same_density", q.inertia_error_same_density},
                    {"inertia_error_mass_matched", q.inertia_error_mass_matched},
                    {"sphericity_mesh", q.sphericity_mesh},
                    {"sphericity_clump", q.sphericity_clump}};
  }
  if (t.fill) {
    const TemplateFill& f = *t.fill;
    j["fill"] = {{"grid_resolution", f.grid_resolution},
                 {"candidates", f.candidates},
                 {"grid_iou", f.grid_iou},
                 {"grid_spill", f.grid_spill},
                 {"grid_uncovered", f.grid_uncovered},
                 {"build_seconds", f.build_seconds}};
  }
  if (t.source) {
    const TemplateSource& s = *t.source;
    j["source"] = {{"kind", s.kind},
                   {"file", s.file},
                   {"mesh_unit", s.mesh_unit},
                   {"unit_to_m", s.unit_to_m},
                   {"shape_class", s.shape_class},
                   {"dimensions_LIS_m", vec(s.dimensions_m)},
                   {"n_faces", s.n_faces},
                   {"body_from_source", "x_body = rotation * (x_source * unit_to_m - origin_m)"},
                   {"rotation", mat(s.rotation)},
                   {"origin_m", vec(s.origin_m)}};
    if (!s.photo.empty()) j["source"]["photo"] = s.photo;
    if (s.particle_id >= 0) j["source"]["particle_id"] = s.particle_id;
    if (s.harmonics > 0) j["source"]["harmonics"] = s.harmonics;
  }
  return j.dump(2) + "\n";
}

namespace {

ClumpTemplateRecord from_json(const nlohmann::json& j, std::string_view where,
                              const std::string& default_name) {
  Reader rd{std::string(where)};
  if (!j.is_object()) rd.fail("(top level)", "expected an object with a 'spheres' array");
  try {
    const std::string lu = rd.string_or(j, "length_unit", "m", "");
    try {
      rd.unit = length_unit_to_m(lu);
    } catch (const std::invalid_argument& e) {
      rd.fail("length_unit", e.what());
    }
    const double u = rd.unit;
    ClumpTemplateRecord t;
    t.name = rd.string_or(j, "name", default_name, "");
    const nlohmann::json& spheres = rd.need(j, "", "spheres");
    if (!spheres.is_array() || spheres.empty()) rd.fail("spheres", "must be a non-empty array");
    for (std::size_t k = 0; k < spheres.size(); ++k) {
      const std::string f = "spheres[" + std::to_string(k) + "].";
      TemplateSphere s;
      s.center = rd.vec3(rd.need(spheres[k], f, "center"), f + "center", u);
      s.radius = rd.number(rd.need(spheres[k], f, "radius"), f + "radius") * u;
      if (!(s.radius > 0))
        rd.fail(f + "radius",
                "= " + std::to_string(s.radius / u) + " " + lu + "; radii must be > 0");
      t.spheres.push_back(s);
    }
    if (j.contains("mass_properties")) {
      const nlohmann::json& mp = j.at("mass_properties");
      const std::string p = "mass_properties.";
      TemplateMassProperties m;
      m.density = rd.number(rd.need(mp, p, "density"), p + "density");
      if (!(m.density > 0)) rd.fail(p + "density", "must be > 0 kg/m^3");
      m.mass = rd.number(rd.need(mp, p, "mass"), p + "mass");
      if (!(m.mass > 0)) rd.fail(p + "mass", "must be > 0 kg");
      m.volume = mp.contains("volume") ? rd.number(mp.at("volume"), p + "volume") * u * u * u
                                       : m.mass / m.density;
      m.center_of_mass = rd.vec3(rd.need(mp, p, "center_of_mass"), p + "center_of_mass", u);
      m.inertia = rd.mat3(rd.need(mp, p, "inertia"), p + "inertia", u * u);
      if (mp.contains("principal_moments"))
        m.principal_moments = rd.vec3(mp.at("principal_moments"), p + "principal_moments", u * u);
      if (mp.contains("principal_axes_columns"))
        m.principal_axes =
            rd.mat3(mp.at("principal_axes_columns"), p + "principal_axes_columns", 1);
      t.mass = m;
    }
    if (j.contains("metrics")) {
      const nlohmann::json& q = j.at("metrics");
      const std::string p = "metrics.";
      TemplateMetrics m;
      auto n = [&](const char* k) { return rd.number_or(q, k, 0.0, p); };
      m.n_spheres = static_cast<int>(n("n_spheres"));
      m.r_min_m = n("r_min_m"), m.r_max_m = n("r_max_m"), m.d_eq_m = n("d_eq_m");
      m.volume_ratio = n("volume_ratio"), m.iou = n("iou"), m.spill = n("spill");
      m.uncovered = n("uncovered"), m.voxel_error = n("voxel_error");
      m.voxel_resolution = static_cast<int>(n("voxel_resolution"));
      m.mean_dev_mesh_to_clump = n("mean_dev_mesh_to_clump");
      m.max_dev_mesh_to_clump = n("max_dev_mesh_to_clump");
      m.mean_dev_clump_to_mesh = n("mean_dev_clump_to_mesh");
      m.max_dev_clump_to_mesh = n("max_dev_clump_to_mesh");
      m.hausdorff = n("hausdorff");
      m.inertia_error_same_density = n("inertia_error_same_density");
      m.inertia_error_mass_matched = n("inertia_error_mass_matched");
      m.sphericity_mesh = n("sphericity_mesh"), m.sphericity_clump = n("sphericity_clump");
      t.metrics = m;
    }
    if (j.contains("fill")) {
      const nlohmann::json& q = j.at("fill");
      const std::string p = "fill.";
      TemplateFill f;
      f.grid_resolution = static_cast<int>(rd.number_or(q, "grid_resolution", 0, p));
      f.candidates = static_cast<int>(rd.number_or(q, "candidates", 0, p));
      f.grid_iou = rd.number_or(q, "grid_iou", 0, p);
      f.grid_spill = rd.number_or(q, "grid_spill", 0, p);
      f.grid_uncovered = rd.number_or(q, "grid_uncovered", 0, p);
      f.build_seconds = rd.number_or(q, "build_seconds", 0, p);
      t.fill = f;
    }
    if (j.contains("source")) {
      const nlohmann::json& q = j.at("source");
      const std::string p = "source.";
      TemplateSource s;
      s.kind = rd.string_or(q, "kind", "", p);
      s.file = rd.string_or(q, "file", "", p);
      s.mesh_unit = rd.string_or(q, "mesh_unit", "m", p);
      s.unit_to_m = rd.number_or(q, "unit_to_m", 1.0, p);
      s.shape_class = rd.string_or(q, "shape_class", "", p);
      if (q.contains("dimensions_LIS_m"))
        s.dimensions_m = rd.vec3(q.at("dimensions_LIS_m"), p + "dimensions_LIS_m", 1);
      s.n_faces = static_cast<int>(rd.number_or(q, "n_faces", 0, p));
      if (q.contains("rotation")) s.rotation = rd.mat3(q.at("rotation"), p + "rotation", 1);
      if (q.contains("origin_m")) s.origin_m = rd.vec3(q.at("origin_m"), p + "origin_m", 1);
      s.photo = rd.string_or(q, "photo", "", p);
      s.particle_id = static_cast<int>(rd.number_or(q, "particle_id", -1, p));
      s.harmonics = static_cast<int>(rd.number_or(q, "harmonics", 0, p));
      t.source = s;
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(rd.where + ": wrong type in a field: " + e.what());
  }
}

}  // namespace

ClumpTemplateRecord template_from_json(const std::string& text, std::string_view where,
                                       const std::string& default_name) {
  return from_json(parse_json(text, where), where, default_name);
}

ClumpTemplateRecord read_template_json(const std::filesystem::path& file) {
  return from_json(read_json_file(file, "the clump template"), file.string(), file.stem().string());
}

}  // namespace core

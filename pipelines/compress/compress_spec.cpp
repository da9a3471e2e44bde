#include "pipelines/compress/compress_spec.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipelines/common/scenario.hpp"

namespace pipelines {
namespace {

std::filesystem::path relative_to(const Config& cfg, const std::string& p) {
  std::filesystem::path f = p;
  if (f.is_relative()) f = std::filesystem::path(cfg.origin()).parent_path() / f;
  return f;
}

}  // namespace

std::array<double, kShapeClasses> read_library_shape_ratio(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the shape library");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("shape_ratio"))
    throw std::invalid_argument(file.string() + ": no 'shape_ratio' field");
  const nlohmann::json& r = j.at("shape_ratio");
  std::array<double, kShapeClasses> out{};
  try {
    if (r.is_array()) {
      if (r.size() != kShapeClasses)
        throw std::invalid_argument(
            file.string() + ": shape_ratio has " + std::to_string(r.size()) +
            " entries; expected 5 (ellipsoid, cone, sheet, prism, cylinder)");
      for (int k = 0; k < kShapeClasses; ++k) out[k] = r[k].get<double>();
    } else if (r.is_object()) {
      for (auto it = r.begin(); it != r.end(); ++it) {
        std::string name = it.key();
        std::transform(name.begin(), name.end(), name.begin(), ::tolower);
        out[static_cast<int>(shape_from_name(name))] = it.value().get<double>();
      }
    } else {
      throw std::invalid_argument(file.string() + ": shape_ratio must be an object or an array");
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": shape_ratio: " + e.what());
  }
  return out;
}

namespace {

/// Throws SpecError for `key` unless `ok`.
void require(bool ok, const char* key, const std::string& message) {
  if (!ok) throw SpecError(key, message);
}
void require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) throw SpecError(key, message);
}

/// The longest particle (the largest sieve size times the most elongated class) must fit in
/// the drum. A template file is scaled so that its intermediate extent is the sieve size, so
/// its elongation is its longest over its intermediate bounding-box extent.
void validate_fit(const CompressSpec& s) {
  const FactorySpec& f = s.factory;
  double longest = 0;
  std::string longest_class;
  for (int k = 0; k < kShapeClasses; ++k) {
    if (!(f.shape_ratio[k] > 0)) continue;
    double elongation = f.shapes[k].elongation;
    if (f.shapes[k].file_template) {
      const dem::Vec3 e = template_half_extents(*f.shapes[k].file_template);
      double ext[3] = {e.x, e.y, e.z};
      std::sort(ext, ext + 3);
      elongation = ext[1] > 0 ? ext[2] / ext[1] : 1.0;
    }
    if (elongation * f.grading.d_max > longest) {
      longest = elongation * f.grading.d_max;
      longest_class = std::string(shape_name(ShapeClass(k))) +
                      (f.shapes[k].file_template ? " (template file)" : "");
    }
  }
  require(longest < s.drum.diameter, "drum.diameter",
          "the drum is too small for the largest particle: L = " + std::to_string(longest * 1e3) +
              " mm (D = " + std::to_string(f.grading.d_max * 1e3) + " mm x the elongation " +
              "of the " + longest_class + " class) must be below the diameter");
}

}  // namespace

void validate(const CompressSpec& s) {
  // --- sample: mass and grading ---------------------------------------------------------
  const FactorySpec& f = s.factory;
  require(f.target_mass > 0, "sample.mass", "must be > 0");
  try {
    validate(f.grading);
  } catch (const std::invalid_argument& e) {
    const Grading& g = f.grading;
    bool list_bad = g.sieves.empty();
    for (std::size_t q = 0; q < g.sieves.size(); ++q)
      list_bad |= !(g.sieves[q] > 0) || (q > 0 && !(g.sieves[q] > g.sieves[q - 1]));
    // The checks of validate(Grading), in its order; a last sieve unlike D names D.
    const char* key = !(g.n > 0 && g.n <= 1) ? "grading.n"
                      : !(g.d_max > 0)        ? "grading.d_max"
                      : list_bad              ? "grading.sieves"
                                              : "grading.d_max";
    throw SpecError(key, e.what());
  }
  require(f.cutoff > 0 && f.cutoff < f.grading.d_max, "grading.cutoff",
          "must be > 0 and below D (grading.d_max)");

  // --- shapes ---------------------------------------------------------------------------
  double ratio_sum = 0;
  for (int k = 0; k < kShapeClasses; ++k) {
    require(f.shape_ratio[k] >= 0, "shapes.ratio",
            "the ratio of '" + std::string(shape_name(ShapeClass(k))) + "' is " +
                std::to_string(f.shape_ratio[k]) + "; ratios must be >= 0");
    ratio_sum += f.shape_ratio[k];
  }
  require(ratio_sum > 0, "shapes.ratio", "all shape ratios are zero; at least one must be > 0");
  require(f.resolution.spheres_along >= 1, "shapes.spheres_along", "must be >= 1");
  require(f.resolution.max_rows >= 1, "shapes.max_rows", "must be >= 1");
  require(f.resolution.max_spacing > 0, "shapes.max_spacing", "must be > 0");
  require(f.resolution.min_radius_fraction > 0 && f.resolution.min_radius_fraction <= 1,
          "shapes.min_radius_fraction", "expected a value in (0, 1]");
  for (int k = 0; k < kShapeClasses; ++k) {
    const std::string key = "shapes." + std::string(shape_name(ShapeClass(k)));
    require(f.shapes[k].elongation >= 1, key + ".elongation", "L/I must be >= 1");
    require(f.shapes[k].flatness > 0 && f.shapes[k].flatness <= 1, key + ".flatness",
            "S/I must be in (0, 1]");
  }

  // --- drum -----------------------------------------------------------------------------
  require(s.drum.diameter > 0, "drum.diameter", "must be > 0");
  require(s.drum.height > 0, "drum.height", "must be > 0");
  validate_fit(s);

  // --- deposition and loading -----------------------------------------------------------
  const DepositionSpec& d = s.deposition;
  require(d.fill_height >= 0, "deposition.fill_height", "must be >= 0 (0 = automatic)");
  require(d.initial_speed >= 0, "deposition.initial_speed", "must be >= 0 (downward)");
  require(d.settle_speed > 0, "deposition.settle_speed", "must be > 0");
  require(d.check_interval > 0, "deposition.check_interval", "must be > 0");
  require(d.max_time > 0, "deposition.max_time", "must be > 0");
  require(d.min_time >= 0 && d.min_time < d.max_time, "deposition.min_time",
          "must be >= 0 and below deposition.max_time");
  const LoadingSpec& l = s.loading;
  require(l.rate > 0, "compression.rate", "must be > 0");
  require(l.target_stress > 0, "compression.target_stress", "must be > 0");
  require(l.max_strain > 0 && l.max_strain < 1, "compression.max_strain",
          "expected a value in (0, 1)");
  require(l.record_strain > 0, "compression.record_strain", "must be > 0");
  require(l.snapshot_strain > 0, "compression.snapshot_strain", "must be > 0");

  // --- analysis and checkpoints ---------------------------------------------------------
  const AnalysisSpec& a = s.analysis;
  for (double v : a.stresses) require(v > 0, "analysis.stresses", "stresses must be > 0");
  for (std::size_t k = 0; k < a.moduli_breaks.size(); ++k)
    require(a.moduli_breaks[k] > 0 && (k == 0 || a.moduli_breaks[k] > a.moduli_breaks[k - 1]),
            "analysis.moduli_breaks", "expected ascending stresses > 0");
  require(a.typical_points >= 1 && a.typical_points <= 10, "analysis.typical_points",
          "expected 1..10");
  require(a.strong_fraction > 0 && a.strong_fraction < 1, "analysis.strong_fraction",
          "expected (0, 1)");
  require(a.section_thickness >= 0, "analysis.section_thickness", "must be >= 0 (0 = automatic)");
  require(a.height_bins >= 1 && a.height_bins <= 100, "analysis.height_bins", "expected 1..100");
  require(s.checkpoint.wall_interval >= 0, "checkpoint.wall_interval",
          "must be >= 0 (0 = no periodic checkpoints)");
  require(s.checkpoint.step_interval >= 0, "checkpoint.step_interval",
          "must be >= 0 (0 = no step-based checkpoints)");
}

CompressSpec read_compress_spec(const Config& cfg) {
  // Every default lives in the structs (compress_spec.hpp, particle_factory.hpp): the reader
  // falls back to the value already there.
  CompressSpec s;
  // --- materials and the DEM settings -------------------------------------------------
  s.materials = read_materials(cfg);
  s.settings = read_settings(cfg, "simulation");
  auto material = [&](const std::string& key, const std::string& fallback) {
    const std::string name = cfg.string_or(key, fallback);
    try {
      return s.materials.index(name);
    } catch (const std::invalid_argument& e) {
      cfg.fail(key, e.what());
    }
  };
  s.particle_material = material("sample.material", s.particle_material_name);
  s.wall_material = material("drum.material", s.wall_material_name);

  // --- sample: mass and grading ---------------------------------------------------------
  FactorySpec& f = s.factory;
  f.density = s.materials.material(s.particle_material).density;
  f.target_mass = cfg.number_or("sample.mass", Unit::kMass, f.target_mass);
  f.grading.n = cfg.number_or("grading.n", Unit::kNone, f.grading.n);
  f.grading.d_max = cfg.number_or("grading.d_max", Unit::kLength, f.grading.d_max);
  if (cfg.has("grading.sieves")) f.grading.sieves = cfg.numbers("grading.sieves", Unit::kLength);
  f.cutoff = cfg.number_or("grading.cutoff", Unit::kLength, f.cutoff);
  const std::string fines = cfg.string_or("grading.fines", "keep_fraction");
  if (fines == "keep_fraction")
    f.fines = FinesPolicy::kKeepFraction;
  else if (fines == "drop")
    f.fines = FinesPolicy::kDrop;
  else
    cfg.fail("grading.fines", "expected \"keep_fraction\" (default) or \"drop\"");

  // --- shapes ---------------------------------------------------------------------------
  if (cfg.has("shapes.library") && cfg.has("shapes.ratio"))
    cfg.fail("shapes.library", "give either shapes.ratio or shapes.library, not both");
  if (cfg.has("shapes.ratio")) {
    const std::vector<double> r = cfg.numbers("shapes.ratio", Unit::kNone);
    if (r.size() != kShapeClasses)
      cfg.fail("shapes.ratio", "expected 5 numbers: ellipsoid, cone, sheet, prism, cylinder");
    std::copy(r.begin(), r.end(), f.shape_ratio.begin());
  } else if (cfg.has("shapes.library")) {
    const std::filesystem::path lib = relative_to(cfg, cfg.string("shapes.library"));
    try {
      f.shape_ratio = read_library_shape_ratio(lib);
    } catch (const std::exception& e) {
      cfg.fail("shapes.library", e.what());
    }
  }
  TemplateResolution& res = f.resolution;
  res.spheres_along = static_cast<int>(cfg.integer_or("shapes.spheres_along", res.spheres_along));
  res.max_rows = static_cast<int>(cfg.integer_or("shapes.max_rows", res.max_rows));
  res.max_spacing = cfg.number_or("shapes.max_spacing", Unit::kNone, res.max_spacing);
  res.min_radius_fraction =
      cfg.number_or("shapes.min_radius_fraction", Unit::kNone, res.min_radius_fraction);
  for (int k = 0; k < kShapeClasses; ++k) {
    const std::string key = "shapes." + std::string(shape_name(ShapeClass(k)));
    ShapeSpec& sh = f.shapes[k];
    sh.elongation = cfg.number_or(key + ".elongation", Unit::kNone, sh.elongation);
    sh.flatness = cfg.number_or(key + ".flatness", Unit::kNone, sh.flatness);
    if (cfg.has(key + ".template")) {
      try {
        sh.file_template = read_template_json(relative_to(cfg, cfg.string(key + ".template")));
      } catch (const std::exception& e) {
        cfg.fail(key + ".template", e.what());
      }
    }
  }

  // --- drum, deposition, loading --------------------------------------------------------
  s.drum.diameter = cfg.number_or("drum.diameter", Unit::kLength, s.drum.diameter);
  s.drum.height = cfg.number_or("drum.height", Unit::kLength, s.drum.height);
  DepositionSpec& d = s.deposition;
  d.fill_height = cfg.number_or("deposition.fill_height", Unit::kLength, d.fill_height);
  d.initial_speed = cfg.number_or("deposition.initial_speed", Unit::kVelocity, d.initial_speed);
  d.settle_speed = cfg.number_or("deposition.settle_speed", Unit::kVelocity, d.settle_speed);
  d.check_interval = cfg.number_or("deposition.check_interval", Unit::kTime, d.check_interval);
  d.min_time = cfg.number_or("deposition.min_time", Unit::kTime, d.min_time);
  d.max_time = cfg.number_or("deposition.max_time", Unit::kTime, d.max_time);
  LoadingSpec& l = s.loading;
  l.rate = cfg.number_or("compression.rate", Unit::kVelocity, l.rate);
  l.target_stress = cfg.number_or("compression.target_stress", Unit::kPressure, l.target_stress);
  l.max_strain = cfg.number_or("compression.max_strain", Unit::kNone, l.max_strain);
  l.record_strain = cfg.number_or("compression.record_strain", Unit::kNone, l.record_strain);
  l.snapshot_strain = cfg.number_or("compression.snapshot_strain", Unit::kNone, l.snapshot_strain);

  // --- analysis, output, checkpoints ----------------------------------------------------
  AnalysisSpec& a = s.analysis;
  if (cfg.has("analysis.stresses")) a.stresses = cfg.numbers("analysis.stresses", Unit::kPressure);
  std::sort(a.stresses.begin(), a.stresses.end());
  if (cfg.has("analysis.moduli_breaks"))
    a.moduli_breaks = cfg.numbers("analysis.moduli_breaks", Unit::kPressure);
  a.typical_points = static_cast<int>(cfg.integer_or("analysis.typical_points", a.typical_points));
  if (cfg.has("analysis.experimental")) {
    a.experimental = relative_to(cfg, cfg.string("analysis.experimental"));
    if (!std::filesystem::exists(a.experimental))
      cfg.fail("analysis.experimental", "file not found: " + a.experimental.string());
  }
  a.strong_fraction = cfg.number_or("analysis.strong_fraction", Unit::kNone, a.strong_fraction);
  a.section_thickness =
      cfg.number_or("analysis.section_thickness", Unit::kLength, a.section_thickness);
  a.height_bins = static_cast<int>(cfg.integer_or("analysis.height_bins", a.height_bins));
  s.output.plots = cfg.boolean_or("output.plots", s.output.plots);
  s.output.vtk = cfg.boolean_or("output.vtk", s.output.vtk);
  s.output.vtk_contacts = cfg.boolean_or("output.vtk_contacts", s.output.vtk_contacts);
  CheckpointSpec& c = s.checkpoint;
  c.wall_interval = cfg.number_or("checkpoint.wall_interval", Unit::kTime, c.wall_interval);
  c.step_interval = cfg.integer_or("checkpoint.step_interval", c.step_interval);

  try {
    validate(s);
  } catch (const SpecError& e) {
    // A value that breaks a rule may come from a key next to the one the rule names: the
    // shape ratio from shapes.library, the largest size from the last of grading.sieves.
    std::string key = e.key;
    if (key == "shapes.ratio" && !cfg.has(key) && cfg.has("shapes.library")) key = "shapes.library";
    if (key == "grading.d_max" && !cfg.has(key) && cfg.has("grading.sieves"))
      key = "grading.sieves";
    cfg.fail(key, e.message);
  }
  cfg.check_unused();
  return s;
}

}  // namespace pipelines

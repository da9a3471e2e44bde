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

double positive(const Config& cfg, const std::string& key, Unit u, double fallback) {
  const double v = cfg.number_or(key, u, fallback);
  if (!(v > 0)) cfg.fail(key, "must be > 0");
  return v;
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

CompressSpec read_compress_spec(const Config& cfg) {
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
  s.particle_material = material("sample.material", "gangue");
  s.wall_material = material("drum.material", "steel");

  // --- sample: mass and grading ---------------------------------------------------------
  FactorySpec& f = s.factory;
  f.density = s.materials.material(s.particle_material).density;
  f.target_mass = positive(cfg, "sample.mass", Unit::kMass, 2.0);
  f.grading.n = cfg.number_or("grading.n", Unit::kNone, 0.4);
  f.grading.d_max = cfg.number_or("grading.d_max", Unit::kLength, 0.040);
  f.grading.sieves = cfg.has("grading.sieves") ? cfg.numbers("grading.sieves", Unit::kLength)
                                               : std::vector<double>{0.010, 0.020, 0.030, 0.040};
  try {
    validate(f.grading);
  } catch (const std::invalid_argument& e) {
    const std::string key = !(f.grading.n > 0 && f.grading.n <= 1) ? "grading.n"
                            : cfg.has("grading.sieves")            ? "grading.sieves"
                                                                   : "grading.d_max";
    cfg.fail(key, e.what());
  }
  f.cutoff = cfg.number_or("grading.cutoff", Unit::kLength, 0.005);
  if (!(f.cutoff > 0 && f.cutoff < f.grading.d_max))
    cfg.fail("grading.cutoff", "must be > 0 and below D (grading.d_max)");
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
  double ratio_sum = 0;
  for (int k = 0; k < kShapeClasses; ++k) {
    if (!(f.shape_ratio[k] >= 0))
      cfg.fail(cfg.has("shapes.ratio") ? "shapes.ratio" : "shapes.library",
               "the ratio of '" + std::string(shape_name(ShapeClass(k))) + "' is " +
                   std::to_string(f.shape_ratio[k]) + "; ratios must be >= 0");
    ratio_sum += f.shape_ratio[k];
  }
  if (!(ratio_sum > 0))
    cfg.fail(cfg.has("shapes.ratio") ? "shapes.ratio" : "shapes.library",
             "all shape ratios are zero; at least one must be > 0");
  f.resolution.spheres_along = static_cast<int>(cfg.integer_or("shapes.spheres_along", 3));
  if (f.resolution.spheres_along < 1) cfg.fail("shapes.spheres_along", "must be >= 1");
  f.resolution.max_rows = static_cast<int>(cfg.integer_or("shapes.max_rows", 3));
  if (f.resolution.max_rows < 1) cfg.fail("shapes.max_rows", "must be >= 1");
  f.resolution.max_spacing = positive(cfg, "shapes.max_spacing", Unit::kNone, 1.5);
  f.resolution.min_radius_fraction = cfg.number_or("shapes.min_radius_fraction", Unit::kNone, 0.6);
  if (!(f.resolution.min_radius_fraction > 0 && f.resolution.min_radius_fraction <= 1))
    cfg.fail("shapes.min_radius_fraction", "expected a value in (0, 1]");
  for (int k = 0; k < kShapeClasses; ++k) {
    const std::string key = "shapes." + std::string(shape_name(ShapeClass(k)));
    ShapeSpec& sh = f.shapes[k];
    sh.elongation = cfg.number_or(key + ".elongation", Unit::kNone, sh.elongation);
    if (!(sh.elongation >= 1)) cfg.fail(key + ".elongation", "L/I must be >= 1");
    sh.flatness = cfg.number_or(key + ".flatness", Unit::kNone, sh.flatness);
    if (!(sh.flatness > 0 && sh.flatness <= 1))
      cfg.fail(key + ".flatness", "S/I must be in (0, 1]");
    if (cfg.has(key + ".template")) {
      try {
        sh.file_template = read_template_json(relative_to(cfg, cfg.string(key + ".template")));
      } catch (const std::exception& e) {
        cfg.fail(key + ".template", e.what());
      }
    }
  }

  // --- drum -----------------------------------------------------------------------------
  s.drum.diameter = positive(cfg, "drum.diameter", Unit::kLength, 0.120);
  s.drum.height = positive(cfg, "drum.height", Unit::kLength, 0.200);
  {
    // The longest particle (the largest sieve size times the most elongated class) must fit.
    // A template file is scaled so that its intermediate extent is the sieve size, so its
    // elongation is its longest over its intermediate bounding-box extent.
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
    if (longest >= s.drum.diameter)
      cfg.fail(
          "drum.diameter",
          "the drum is too small for the largest particle: L = " + std::to_string(longest * 1e3) +
              " mm (D = " + std::to_string(f.grading.d_max * 1e3) + " mm x the elongation " +
              "of the " + longest_class + " class) must be below the diameter");
  }

  // --- deposition and loading -----------------------------------------------------------
  DepositionSpec& d = s.deposition;
  d.fill_height = cfg.number_or("deposition.fill_height", Unit::kLength, 0.0);
  if (d.fill_height < 0) cfg.fail("deposition.fill_height", "must be >= 0 (0 = automatic)");
  d.initial_speed = cfg.number_or("deposition.initial_speed", Unit::kVelocity, d.initial_speed);
  if (d.initial_speed < 0) cfg.fail("deposition.initial_speed", "must be >= 0 (downward)");
  d.settle_speed = positive(cfg, "deposition.settle_speed", Unit::kVelocity, d.settle_speed);
  d.check_interval = positive(cfg, "deposition.check_interval", Unit::kTime, d.check_interval);
  d.min_time = cfg.number_or("deposition.min_time", Unit::kTime, d.min_time);
  d.max_time = positive(cfg, "deposition.max_time", Unit::kTime, d.max_time);
  if (!(d.min_time >= 0 && d.min_time < d.max_time))
    cfg.fail("deposition.min_time", "must be >= 0 and below deposition.max_time");

  LoadingSpec& l = s.loading;
  l.rate = positive(cfg, "compression.rate", Unit::kVelocity, l.rate);
  l.target_stress = positive(cfg, "compression.target_stress", Unit::kPressure, l.target_stress);
  l.max_strain = cfg.number_or("compression.max_strain", Unit::kNone, l.max_strain);
  if (!(l.max_strain > 0 && l.max_strain < 1))
    cfg.fail("compression.max_strain", "expected a value in (0, 1)");
  l.record_strain = positive(cfg, "compression.record_strain", Unit::kNone, l.record_strain);
  l.snapshot_strain = positive(cfg, "compression.snapshot_strain", Unit::kNone, l.snapshot_strain);

  // --- analysis and output --------------------------------------------------------------
  AnalysisSpec& a = s.analysis;
  if (cfg.has("analysis.stresses")) a.stresses = cfg.numbers("analysis.stresses", Unit::kPressure);
  for (double v : a.stresses)
    if (!(v > 0)) cfg.fail("analysis.stresses", "stresses must be > 0");
  std::sort(a.stresses.begin(), a.stresses.end());
  if (cfg.has("analysis.moduli_breaks"))
    a.moduli_breaks = cfg.numbers("analysis.moduli_breaks", Unit::kPressure);
  for (std::size_t k = 0; k < a.moduli_breaks.size(); ++k)
    if (!(a.moduli_breaks[k] > 0) || (k > 0 && !(a.moduli_breaks[k] > a.moduli_breaks[k - 1])))
      cfg.fail("analysis.moduli_breaks", "expected ascending stresses > 0");
  a.typical_points = static_cast<int>(cfg.integer_or("analysis.typical_points", 4));
  if (a.typical_points < 1 || a.typical_points > 10)
    cfg.fail("analysis.typical_points", "expected 1..10");
  if (cfg.has("analysis.experimental")) {
    a.experimental = relative_to(cfg, cfg.string("analysis.experimental"));
    if (!std::filesystem::exists(a.experimental))
      cfg.fail("analysis.experimental", "file not found: " + a.experimental.string());
  }
  a.strong_fraction = cfg.number_or("analysis.strong_fraction", Unit::kNone, a.strong_fraction);
  if (!(a.strong_fraction > 0 && a.strong_fraction < 1))
    cfg.fail("analysis.strong_fraction", "expected (0, 1)");
  a.section_thickness = cfg.number_or("analysis.section_thickness", Unit::kLength, 0.0);
  if (a.section_thickness < 0)
    cfg.fail("analysis.section_thickness", "must be >= 0 (0 = automatic)");
  a.height_bins = static_cast<int>(cfg.integer_or("analysis.height_bins", 10));
  if (a.height_bins < 1 || a.height_bins > 100) cfg.fail("analysis.height_bins", "expected 1..100");

  s.output.plots = cfg.boolean_or("output.plots", true);
  s.output.vtk = cfg.boolean_or("output.vtk", true);
  s.output.vtk_contacts = cfg.boolean_or("output.vtk_contacts", true);

  CheckpointSpec& c = s.checkpoint;
  c.wall_interval = cfg.number_or("checkpoint.wall_interval", Unit::kTime, c.wall_interval);
  if (!(c.wall_interval >= 0))
    cfg.fail("checkpoint.wall_interval", "must be >= 0 (0 = no periodic checkpoints)");
  c.step_interval = cfg.integer_or("checkpoint.step_interval", c.step_interval);
  if (c.step_interval < 0)
    cfg.fail("checkpoint.step_interval", "must be >= 0 (0 = no step-based checkpoints)");
  cfg.check_unused();
  return s;
}

}  // namespace pipelines

#include "pipelines/compress/compress_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/shape_library.hpp"
#include "core/template_library.hpp"
#include "pipelines/common/body_template.hpp"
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

/// Fills the factory's measured sieve classes, totals and mean proportions from a
/// templates.json (core/template_library.hpp); template files relative to it.
void read_template_library_into(const std::filesystem::path& file, FactorySpec& f) {
  const core::TemplateLibrary lib = core::read_template_library(file);
  f.shape_ratio = lib.shape_ratio;
  std::array<double, core::kNumShapeClasses> n{}, e{}, fl{};
  for (const core::TemplateCell& c : lib.cells) {
    auto it = std::find_if(f.measured.begin(), f.measured.end(),
                           [&](const MeasuredSieve& m) { return m.label == c.size_class; });
    if (it == f.measured.end()) {
      MeasuredSieve m;
      m.label = c.size_class;
      m.lo = c.sieve_lo_mm * 1e-3;
      m.hi = c.sieve_hi_mm * 1e-3;
      f.measured.push_back(m);
      it = f.measured.end() - 1;
    }
    const int k = static_cast<int>(c.shape);
    it->ratio[k] += c.count;
    for (const core::TemplateEntry& t : c.templates) {
      TemplateChoice ch;
      ch.name = std::filesystem::path(t.file).stem().string();
      ch.record = core::read_template_json(file.parent_path() / t.file);
      ch.weight = t.weight;
      it->templates[k].push_back(std::move(ch));
    }
    n[k] += c.count;
    e[k] += c.count * c.elongation;
    fl[k] += c.count * c.flatness;
  }
  for (int k = 0; k < core::kNumShapeClasses; ++k)
    if (n[k] > 0) f.measured_proportions[k] = core::ShapeProportions{e[k] / n[k], fl[k] / n[k]};
}

}  // namespace

std::filesystem::path default_template_cache() {
  if (const char* d = std::getenv("GANGUE_CACHE_DIR"); d && *d)
    return std::filesystem::path(d) / "templates";
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d)
    return std::filesystem::path(d) / "gangue" / "templates";
  if (const char* d = std::getenv("HOME"); d && *d)
    return std::filesystem::path(d) / ".cache" / "gangue" / "templates";
  return {};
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
  // shapes.templates (measured shapes) replaces the config's shapes.ratio, so that a
  // project's compression config runs with its library (gangue run); shapes.ratio and
  // shapes.library exclude each other, and shapes.library excludes shapes.templates.
  if (cfg.has("shapes.library") && (cfg.has("shapes.ratio") || cfg.has("shapes.templates")))
    cfg.fail("shapes.library",
             "give one of shapes.ratio, shapes.library and shapes.templates");
  const std::string ratio_key = cfg.has("shapes.templates") ? "shapes.templates"
                                : cfg.has("shapes.library") ? "shapes.library"
                                                            : "shapes.ratio";
  if (cfg.has("shapes.templates") && cfg.has("shapes.ratio"))
    cfg.numbers("shapes.ratio", Unit::kNone);  // replaced by the library's (read: not unknown)
  if (cfg.has("shapes.ratio") && !cfg.has("shapes.templates")) {
    const std::vector<double> r = cfg.numbers("shapes.ratio", Unit::kNone);
    if (r.size() != core::kNumShapeClasses)
      cfg.fail("shapes.ratio", "expected " + std::to_string(core::kNumShapeClasses) +
                                   " numbers: " + core::shape_class_list());
    std::copy(r.begin(), r.end(), f.shape_ratio.begin());
  } else if (cfg.has("shapes.library")) {
    const std::filesystem::path lib = relative_to(cfg, cfg.string("shapes.library"));
    try {
      f.shape_ratio = core::read_library(lib).shape_ratio;
    } catch (const std::exception& e) {
      cfg.fail("shapes.library", e.what());
    }
  }
  if (cfg.has("shapes.templates")) {
    const std::filesystem::path file = relative_to(cfg, cfg.string("shapes.templates"));
    try {
      read_template_library_into(file, f);
    } catch (const std::exception& e) {
      cfg.fail("shapes.templates", e.what());
    }
  }
  double ratio_sum = 0;
  for (int k = 0; k < core::kNumShapeClasses; ++k) {
    if (!(f.shape_ratio[k] >= 0))
      cfg.fail(ratio_key, "the ratio of '" + core::to_string(core::ShapeClass(k)) + "' is " +
                              std::to_string(f.shape_ratio[k]) + "; ratios must be >= 0");
    ratio_sum += f.shape_ratio[k];
  }
  if (!(ratio_sum > 0)) cfg.fail(ratio_key, "all shape ratios are zero; at least one must be > 0");
  TemplateFillSpec& fill = f.fill;
  fill.n_spheres = static_cast<int>(cfg.integer_or("shapes.spheres", fill.n_spheres));
  if (fill.n_spheres < 1 || fill.n_spheres > 1000)
    cfg.fail("shapes.spheres", "expected 1 to 1000 spheres per template");
  fill.min_radius_ratio =
      cfg.number_or("shapes.min_radius_ratio", Unit::kNone, fill.min_radius_ratio);
  if (!(fill.min_radius_ratio > 0 && fill.min_radius_ratio <= 1))
    cfg.fail("shapes.min_radius_ratio", "expected a value in (0, 1]");
  fill.prism_sides = static_cast<int>(cfg.integer_or("shapes.prism_sides", fill.prism_sides));
  if (fill.prism_sides < 3) cfg.fail("shapes.prism_sides", "must be >= 3");
  fill.rounding = cfg.number_or("shapes.rounding", Unit::kNone, fill.rounding);
  if (!(fill.rounding > 0 && fill.rounding <= 1))
    cfg.fail("shapes.rounding", "expected a value in (0, 1]");
  fill.cache_dir = cfg.has("shapes.cache") ? std::filesystem::path(cfg.string("shapes.cache"))
                                           : default_template_cache();
  if (!fill.cache_dir.empty()) fill.cache_dir = relative_to(cfg, fill.cache_dir.string());
  for (int k = 0; k < core::kNumShapeClasses; ++k) {
    const std::string key = "shapes." + core::to_string(core::ShapeClass(k));
    ShapeSpec& sh = f.shapes[k];
    sh.elongation = cfg.number_or(key + ".elongation", Unit::kNone, sh.elongation);
    if (!(sh.elongation >= 1)) cfg.fail(key + ".elongation", "L/I must be >= 1");
    sh.flatness = cfg.number_or(key + ".flatness", Unit::kNone, sh.flatness);
    if (!(sh.flatness > 0 && sh.flatness <= 1))
      cfg.fail(key + ".flatness", "S/I must be in (0, 1]");
    if (cfg.has(key + ".template")) {
      try {
        sh.file_template = core::read_template_json(relative_to(cfg, cfg.string(key + ".template")));
        unit_template(*sh.file_template, f.density);  // refuses a template without extent
      } catch (const std::exception& e) {
        cfg.fail(key + ".template", e.what());
      }
    }
  }

  // --- drum -----------------------------------------------------------------------------
  s.drum.diameter = positive(cfg, "drum.diameter", Unit::kLength, 0.120);
  s.drum.height = positive(cfg, "drum.height", Unit::kLength, 0.200);
  {
    // The longest particle (the largest sieve size times the most elongated template that
    // can be drawn) must fit. Templates are scaled so that their intermediate dimension is
    // the sieve size, so a template's elongation is its L over its I.
    double longest = 0;
    std::string longest_class;
    auto consider = [&](double elongation, const std::string& what) {
      if (elongation * f.grading.d_max > longest) {
        longest = elongation * f.grading.d_max;
        longest_class = what;
      }
    };
    for (int k = 0; k < core::kNumShapeClasses; ++k) {
      const std::string name = core::to_string(core::ShapeClass(k));
      if (f.shapes[k].file_template)
        consider(unit_template(*f.shapes[k].file_template, f.density).length,
                 name + " (template file)");
      else if (f.shape_ratio[k] > 0 && f.measured.empty())
        consider(f.shapes[k].elongation, name);
      for (const MeasuredSieve& m : f.measured)
        for (const TemplateChoice& t : m.templates[k])
          consider(unit_template(t.record, f.density).length, name + " (template " + t.name + ")");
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

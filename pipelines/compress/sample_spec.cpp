#include "pipelines/compress/sample_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/shape_library.hpp"
#include "core/template_library.hpp"
#include "pipelines/common/body_template.hpp"
#include "pipelines/common/scenario.hpp"

namespace pipelines {
namespace {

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

void require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) throw SpecError(key, message);
}

void validate_fit(const FactorySpec& f, double diameter, const std::string& key) {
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
  require(
      longest < diameter, key,
      "the container is too small for the largest particle: L = " + std::to_string(longest * 1e3) +
          " mm (D = " + std::to_string(f.grading.d_max * 1e3) + " mm x the elongation of the " +
          longest_class + " class) must be below the diameter");
}

void validate(const SampleSpec& s) {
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
                      : !(g.d_max > 0)       ? "grading.d_max"
                      : list_bad             ? "grading.sieves"
                                             : "grading.d_max";
    throw SpecError(key, e.what());
  }
  require(f.cutoff > 0 && f.cutoff < f.grading.d_max, "grading.cutoff",
          "must be > 0 and below D (grading.d_max)");

  // --- shapes ---------------------------------------------------------------------------
  double ratio_sum = 0;
  for (int k = 0; k < core::kNumShapeClasses; ++k) {
    require(f.shape_ratio[k] >= 0, "shapes.ratio",
            "the ratio of '" + std::string(core::shape_name(core::ShapeClass(k))) + "' is " +
                std::to_string(f.shape_ratio[k]) + "; ratios must be >= 0");
    ratio_sum += f.shape_ratio[k];
  }
  require(ratio_sum > 0, "shapes.ratio", "all shape ratios are zero; at least one must be > 0");
  const TemplateFillSpec& fill = f.fill;
  require(fill.n_spheres >= 1 && fill.n_spheres <= 1000, "shapes.spheres",
          "expected 1 to 1000 spheres per template");
  require(fill.min_radius_ratio > 0 && fill.min_radius_ratio <= 1, "shapes.min_radius_ratio",
          "expected a value in (0, 1]");
  require(fill.accuracy == 0 || (fill.accuracy > 0 && fill.accuracy < 1), "shapes.accuracy",
          "expected a target IoU in (0, 1), got " + std::to_string(fill.accuracy));
  require(fill.prism_sides >= 3, "shapes.prism_sides", "must be >= 3");
  require(fill.rounding > 0 && fill.rounding <= 1, "shapes.rounding", "expected a value in (0, 1]");
  for (int k = 0; k < core::kNumShapeClasses; ++k) {
    const std::string key = "shapes." + std::string(core::shape_name(core::ShapeClass(k)));
    require(f.shapes[k].elongation >= 1, key + ".elongation", "L/I must be >= 1");
    require(f.shapes[k].flatness > 0 && f.shapes[k].flatness <= 1, key + ".flatness",
            "S/I must be in (0, 1]");
  }
}

void validate(const DepositionSpec& d) {
  require(d.fill_height >= 0, "deposition.fill_height", "must be >= 0 (0 = automatic)");
  require(d.initial_speed >= 0, "deposition.initial_speed", "must be >= 0 (downward)");
  require(d.settle_speed > 0, "deposition.settle_speed", "must be > 0");
  require(d.check_interval > 0, "deposition.check_interval", "must be > 0");
  require(d.max_time > 0, "deposition.max_time", "must be > 0");
  require(d.min_time >= 0 && d.min_time < d.max_time, "deposition.min_time",
          "must be >= 0 and below deposition.max_time");
}

void fail_spec(const Config& cfg, const SpecError& e) {
  // A value that breaks a rule may come from a key next to the one the rule names: the
  // shape ratio from shapes.library, the largest size from the last of grading.sieves.
  std::string key = e.key;
  if (key == "shapes.ratio" && !cfg.has(key) && cfg.has("shapes.library")) key = "shapes.library";
  if (key == "shapes.ratio" && cfg.has("shapes.templates")) key = "shapes.templates";
  if (key == "grading.d_max" && !cfg.has(key) && cfg.has("grading.sieves")) key = "grading.sieves";
  cfg.fail(key, e.message);
}

SampleSpec read_sample_spec(const Config& cfg) {
  // Every default lives in the structs (sample_spec.hpp, particle_factory.hpp): the reader
  // falls back to the value already there.
  SampleSpec s;
  // --- materials and the DEM settings -------------------------------------------------
  s.materials = read_materials(cfg);
  s.settings = read_settings(cfg, "simulation");
  s.particle_material_name = cfg.string_or("sample.material", s.particle_material_name);
  try {
    s.particle_material = s.materials.index(s.particle_material_name);
  } catch (const std::invalid_argument& e) {
    cfg.fail("sample.material", e.what());
  }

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
  else if (fines == "renormalize")
    f.fines = FinesPolicy::kRenormalize;
  else
    cfg.fail("grading.fines", "expected \"keep_fraction\" (default), \"drop\" or \"renormalize\"");

  // --- shapes ---------------------------------------------------------------------------
  // shapes.templates (measured shapes) replaces the config's shapes.ratio, so that a
  // project's compression config runs with its library (gangue run); shapes.ratio and
  // shapes.library exclude each other, and shapes.library excludes shapes.templates.
  if (cfg.has("shapes.library") && (cfg.has("shapes.ratio") || cfg.has("shapes.templates")))
    cfg.fail("shapes.library", "give one of shapes.ratio, shapes.library and shapes.templates");
  if (cfg.has("shapes.templates") && cfg.has("shapes.ratio"))
    cfg.numbers("shapes.ratio", Unit::kNone);  // replaced by the library's (read: not unknown)
  if (cfg.has("shapes.ratio") && !cfg.has("shapes.templates")) {
    const std::vector<double> r = cfg.numbers("shapes.ratio", Unit::kNone);
    if (r.size() != core::kNumShapeClasses)
      cfg.fail("shapes.ratio", "expected " + std::to_string(core::kNumShapeClasses) +
                                   " numbers: " + core::shape_class_list());
    std::copy(r.begin(), r.end(), f.shape_ratio.begin());
  } else if (cfg.has("shapes.library")) {
    const std::filesystem::path lib = cfg.path("shapes.library");
    try {
      f.shape_ratio = core::read_library(lib).shape_ratio;
    } catch (const std::exception& e) {
      cfg.fail("shapes.library", e.what());
    }
  }
  if (cfg.has("shapes.templates")) {
    const std::filesystem::path file = cfg.path("shapes.templates");
    try {
      read_template_library_into(file, f);
    } catch (const std::exception& e) {
      cfg.fail("shapes.templates", e.what());
    }
  }
  TemplateFillSpec& fill = f.fill;
  fill.n_spheres = static_cast<int>(cfg.integer_or("shapes.spheres", fill.n_spheres));
  fill.min_radius_ratio =
      cfg.number_or("shapes.min_radius_ratio", Unit::kNone, fill.min_radius_ratio);
  fill.accuracy = cfg.number_or("shapes.accuracy", Unit::kNone, fill.accuracy);
  f.sphere_below = cfg.number_or("shapes.sphere_below", Unit::kLength, f.sphere_below);
  if (!(f.sphere_below >= 0) || !std::isfinite(f.sphere_below))
    cfg.fail("shapes.sphere_below", "expected a length >= 0 (0: every particle a clump)");
  fill.prism_sides = static_cast<int>(cfg.integer_or("shapes.prism_sides", fill.prism_sides));
  fill.rounding = cfg.number_or("shapes.rounding", Unit::kNone, fill.rounding);
  fill.cache_dir = cfg.has("shapes.cache") ? std::filesystem::path(cfg.string("shapes.cache"))
                                           : default_template_cache();
  if (!fill.cache_dir.empty()) fill.cache_dir = cfg.relative_to_file(fill.cache_dir);
  for (int k = 0; k < core::kNumShapeClasses; ++k) {
    const std::string key = "shapes." + std::string(core::shape_name(core::ShapeClass(k)));
    ShapeSpec& sh = f.shapes[k];
    sh.elongation = cfg.number_or(key + ".elongation", Unit::kNone, sh.elongation);
    sh.flatness = cfg.number_or(key + ".flatness", Unit::kNone, sh.flatness);
    if (cfg.has(key + ".template")) {
      try {
        sh.file_template = core::read_template_json(cfg.path(key + ".template"));
        unit_template(*sh.file_template, f.density);  // refuses a template without extent
      } catch (const std::exception& e) {
        cfg.fail(key + ".template", e.what());
      }
    }
  }

  try {
    validate(s);
  } catch (const SpecError& e) {
    fail_spec(cfg, e);
  }
  return s;
}

DepositionSpec read_deposition_spec(const Config& cfg) {
  DepositionSpec d;
  d.fill_height = cfg.number_or("deposition.fill_height", Unit::kLength, d.fill_height);
  d.initial_speed = cfg.number_or("deposition.initial_speed", Unit::kVelocity, d.initial_speed);
  d.settle_speed = cfg.number_or("deposition.settle_speed", Unit::kVelocity, d.settle_speed);
  d.check_interval = cfg.number_or("deposition.check_interval", Unit::kTime, d.check_interval);
  d.min_time = cfg.number_or("deposition.min_time", Unit::kTime, d.min_time);
  d.max_time = cfg.number_or("deposition.max_time", Unit::kTime, d.max_time);
  return d;
}

}  // namespace pipelines

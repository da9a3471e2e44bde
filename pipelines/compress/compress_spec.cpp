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

namespace {

/// Throws SpecError for `key` unless `ok`.
void require(bool ok, const char* key, const std::string& message) {
  if (!ok) throw SpecError(key, message);
}
void require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) throw SpecError(key, message);
}

/// The longest particle (the largest sieve size times the most elongated template that can
/// be drawn) must fit in the drum. Templates are scaled so that their intermediate dimension
/// is the sieve size, so a template's elongation is its L over its I.
void validate_fit(const CompressSpec& s) {
  const FactorySpec& f = s.factory;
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
  require(fill.prism_sides >= 3, "shapes.prism_sides", "must be >= 3");
  require(fill.rounding > 0 && fill.rounding <= 1, "shapes.rounding", "expected a value in (0, 1]");
  for (int k = 0; k < core::kNumShapeClasses; ++k) {
    const std::string key = "shapes." + std::string(core::shape_name(core::ShapeClass(k)));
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
  require(l.platen_diameter >= 0 && l.platen_diameter <= s.drum.diameter,
          "compression.platen_diameter",
          "must be in (0, drum.diameter] (0 or absent = the drum's diameter)");
  if (l.control == LoadControl::kDisplacement) {
    require(l.seating_stress > 0 && l.seating_stress < l.target_stress,
            "compression.seating_stress", "must be > 0 and below compression.target_stress");
    require(l.target_stress > 0, "compression.target_stress", "must be > 0");
    require(l.program.empty(), "compression.program",
            "a stress program needs compression.control = \"stress\"");
  } else {
    require(!l.program.empty(), "compression.program",
            "compression.control = \"stress\" needs at least one [[compression.program]] step "
            "(stress, hold)");
    for (std::size_t k = 0; k < l.program.size(); ++k) {
      const StressStep& st = l.program[k];
      const std::string key = "compression.program." + std::to_string(k);
      require(std::isfinite(st.stress) && st.stress > 0, key + ".stress", "must be > 0");
      require(k > 0 || st.stress > l.seating_stress, key + ".stress",
              "must be above compression.seating_stress (the program starts there)");
      require(k == 0 || st.stress > l.program[k - 1].stress, key + ".stress",
              "must be above the previous step's stress (steps are ascending; no unloading)");
      require(std::isfinite(st.hold) && st.hold > 0, key + ".hold", "must be > 0");
      require(std::isfinite(st.ramp_time) && st.ramp_time >= 0, key + ".ramp_time",
              "must be >= 0 (0 or absent = a jump)");
    }
    require(l.seating_stress > 0, "compression.seating_stress", "must be > 0");
    require(std::isfinite(l.servo_max_speed) && l.servo_max_speed >= 0,
            "compression.servo_max_speed", "must be > 0 (0 or absent = compression.rate)");
    require(l.servo_relaxation > 0 && l.servo_relaxation <= 1, "compression.servo_relaxation",
            "expected a value in (0, 1]");
  }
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
  const std::string control = cfg.string_or("compression.control", "displacement");
  if (control == "displacement")
    l.control = LoadControl::kDisplacement;
  else if (control == "stress")
    l.control = LoadControl::kStress;
  else
    cfg.fail("compression.control", "expected \"displacement\" (default) or \"stress\"");
  const bool stress_control = l.control == LoadControl::kStress;
  // Keys of the other control are refused, not ignored (a program under displacement control
  // or a target_stress under stress control would silently do nothing).
  for (const char* key :
       {"compression.program", "compression.servo_max_speed", "compression.servo_relaxation"})
    if (!stress_control && cfg.has(key))
      cfg.fail(key, "only with compression.control = \"stress\"");
  if (stress_control && cfg.has("compression.target_stress"))
    cfg.fail("compression.target_stress",
             "not used under compression.control = \"stress\": the [[compression.program]] "
             "steps set the stresses");
  const std::size_t n_steps = cfg.array_size("compression.program");
  if (cfg.has("compression.program") && n_steps == 0)
    cfg.fail("compression.program", "expected a list of steps {stress, hold[, ramp_time]}");
  for (std::size_t k = 0; k < n_steps; ++k) {
    const std::string pk = "compression.program." + std::to_string(k);
    StressStep st;
    st.stress = cfg.number(pk + ".stress", Unit::kPressure);
    st.hold = cfg.number(pk + ".hold", Unit::kTime);
    st.ramp_time = cfg.number_or(pk + ".ramp_time", Unit::kTime, 0.0);
    l.program.push_back(st);
  }
  l.servo_max_speed =
      cfg.number_or("compression.servo_max_speed", Unit::kVelocity, l.servo_max_speed);
  l.servo_relaxation =
      cfg.number_or("compression.servo_relaxation", Unit::kNone, l.servo_relaxation);
  l.rate = cfg.number_or("compression.rate", Unit::kVelocity, l.rate);
  l.platen_diameter =
      cfg.number_or("compression.platen_diameter", Unit::kLength, l.platen_diameter);
  l.seating_stress = cfg.number_or("compression.seating_stress", Unit::kPressure, l.seating_stress);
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
    a.experimental = cfg.path("analysis.experimental");
    if (!std::filesystem::exists(a.experimental))
      cfg.fail("analysis.experimental", "file not found: " + a.experimental.string());
  }
  a.strong_fraction = cfg.number_or("analysis.strong_fraction", Unit::kNone, a.strong_fraction);
  a.section_thickness =
      cfg.number_or("analysis.section_thickness", Unit::kLength, a.section_thickness);
  a.height_bins = static_cast<int>(cfg.integer_or("analysis.height_bins", a.height_bins));
  a.compare_study = cfg.boolean_or("analysis.compare_study", a.compare_study);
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
    if (key == "shapes.ratio" && cfg.has("shapes.templates")) key = "shapes.templates";
    if (key == "grading.d_max" && !cfg.has(key) && cfg.has("grading.sieves"))
      key = "grading.sieves";
    cfg.fail(key, e.message);
  }
  cfg.check_unused();
  return s;
}

}  // namespace pipelines

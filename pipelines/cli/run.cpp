// gangue run [PROJECT.toml]: photographs -> shape library -> clump templates -> compression
// test -> report.md, each stage in its own subfolder and skipped when its inputs are unchanged.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/file_names.hpp"
#include "core/json_file.hpp"
#include "core/shape_library.hpp"
#include "core/template_library.hpp"
#include "pipelines/cli/commands.hpp"
#include "pipelines/cli/subprocess.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/common/hash.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/compress_summary.hpp"
#include "shape/scale.hpp"

namespace pipelines {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

/// Runs this executable with `args` (a subcommand) and waits; throws naming the stage.
void run_stage_process(const std::string& stage, const std::vector<std::string>& args) {
  std::cerr << "gangue run: [" << stage << "] gangue";
  for (const std::string& x : args) std::cerr << " " << x;
  std::cerr << "\n";
  int code = 0;
  try {
    code = run_self(args);
  } catch (const std::runtime_error&) {
    throw std::runtime_error("gangue run: cannot start the " + stage + " stage");
  }
  if (code == 128 + SIGINT || code == 128 + SIGTERM)
    throw CommandExit(
        "run: the " + stage + " stage was interrupted" +
            (stage == "compress" ? "; its checkpoint is kept: run the same gangue run again to "
                                   "resume it"
                                 : "; run the same gangue run again to redo it"),
        code);
  if (code != 0)
    throw std::runtime_error("gangue run: the " + stage +
                             " stage failed (see its message above); later stages not run");
}

json read_json(const fs::path& p) {
  return core::read_json_file(p, "the output of an earlier stage");
}

struct RunArgs {
  std::string project;
  CommonOptions common;
};

struct Stage {
  std::string name;
  std::string hash;
  std::vector<std::string> args;
};

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}

/// The compression section of report.md from compress/summary.json: sample, bed, loading,
/// moduli, typical points, force chains (strong > fraction x max force) and motion, as tables.
std::string compression_tables(const CompressSummary& s) {
  std::ostringstream r;
  const SummarySample& sample = s.sample;
  const SummaryBed& bed = s.bed;
  const SummaryLoading& load = s.loading;
  r << "**Sample**: " << sample.particles << " particles (" << sample.spheres << " spheres), "
    << fmt(sample.mass_kg) << " kg, mean sieve size " << fmt(sample.mean_size_mm)
    << " mm, longest particle " << fmt(sample.largest_length_mm) << " mm.";
  if (sample.sphere_particles > 0)
    r << " " << sample.sphere_particles
      << " of the particles are fines drawn as single spheres (`shapes.sphere_below`).";
  r << "\n\n";
  r << "| shape |";
  for (core::ShapeClass c : core::kShapeClasses) r << " " << core::shape_name(c) << " |";
  r << "\n|---|";
  for (int k = 0; k < core::kNumShapeClasses; ++k) r << "---|";
  r << "\n| particles |";
  for (int k = 0; k < core::kNumShapeClasses; ++k) r << " " << sample.shape_count[k] << " |";
  r << "\n\n";
  if (!sample.cells.empty()) {
    // Per sieve class x shape class: what the factory drew, from which templates, and the
    // fallback it took where the library measured nothing (particle_factory.hpp).
    r << "| sieve mm | shape | target share | particles | templates | fallback |\n"
         "|---|---|---|---|---|---|\n";
    for (const SummaryCell& c : sample.cells) {
      std::string names;
      for (const auto& [name, n] : c.templates)
        names += (names.empty() ? "" : ", ") + name + " × " + std::to_string(n);
      r << "| " << fmt(c.sieve_mm[0]) << "–" << fmt(c.sieve_mm[1]) << " | " << c.shape << " | "
        << fmt(c.target_ratio) << " | " << c.count << " | " << names << " | "
        << (c.fallback.empty() ? "–" : c.fallback) << " |\n";
    }
    r << "\n";
  }
  r << "| resolved sizes mm | Talbol class % | target kg | resolved kg | % of sample | particles "
       "|\n"
       "|---|---|---|---|---|---|\n";
  for (const SummaryClass& c : sample.classes) {
    r << "| "
      << (c.count != 0 ? fmt(c.resolved_mm[0]) + "–" + fmt(c.resolved_mm[1])
                       : std::string("(not resolved)"))
      << " | " << fmt(c.table_percent, 4) << " | " << fmt(c.target_kg) << " | " << fmt(c.mass_kg)
      << " | " << fmt(c.percent, 4) << " | " << c.count << " |\n";
  }
  r << "\n**Bed after deposition**: height " << fmt(bed.height_mm) << " mm (highest top "
    << fmt(bed.top_max_mm) << " mm), porosity " << fmt(bed.porosity) << ", dry density "
    << fmt(bed.dry_density_kg_m3, 4) << " kg/m³, settled after " << fmt(bed.deposition_time_s)
    << " s simulated.";
  if (const SummaryLevelling& v = bed.levelling; v.stress_kPa > 0)
    r << " The top was **levelled** before loading: a platen of the drum's diameter carried "
      << fmt(v.stress_kPa) << " kPa and was lifted off; the highest top then stood "
      << fmt(v.top_max_before_mm - v.height_before_mm) << " mm above the mean surface ("
      << fmt(v.height_before_mm) << " mm as deposited), after levelling "
      << fmt(bed.top_max_mm - bed.height_mm) << " mm (the figures above are the levelled bed's).";
  r << "\n\n";
  r << "**Loading**: " << load.stop_reason << "; final stress " << fmt(load.final_stress_MPa)
    << " MPa at strain " << fmt(load.final_strain) << ", final porosity "
    << fmt(load.final_porosity) << ", platen at " << fmt(load.rate_m_s)
    << " m/s from H0 = " << fmt(load.initial_height_mm) << " mm";
  r << " (platen " << fmt(load.platen_diameter_mm) << " mm; stress: " << load.stress_rule
    << "; the curve starts when the platen carries " << fmt(load.seating_stress_kPa)
    << " kPa, after " << fmt(load.approach_mm) << " mm of approach, "
    << fmt(load.seated_above_mean_mm) << " mm above the bed's mean surface)";
  r << "; inertial number ≤ " << fmt(load.quasi_static.inertial_number_max)
    << ", kinetic / elastic energy ≤ " << fmt(load.quasi_static.kinetic_elastic_ratio_max);
  r << ".\n\n";
  if (!s.dem.warnings.empty()) {
    r << "**Warnings of the run**:\n\n";
    for (const std::string& w : s.dem.warnings) r << "- " << w << "\n";
    r << "\n";
  }
  if (!load.stress_drops.empty()) {
    r << "Stress drops (more than 10 % of their peak; *skeleton*: the floor stress fell by at "
         "least "
         "half the platen stress's fraction, the load path through the bed gave way; *platen*: "
         "it fell less, the platen lost its grains while the bed stayed loaded):"
         "\n\n| strain | platen stress MPa | floor stress MPa | elastic energy J | largest "
         "kinetic energy J | reading |\n|---|---|---|---|---|---|\n";
    for (const SummaryStressDrop& d : load.stress_drops)
      r << "| " << fmt(d.strain[0]) << "–" << fmt(d.strain[1]) << " | " << fmt(d.stress_MPa[0])
        << " → " << fmt(d.stress_MPa[1]) << " | " << fmt(d.floor_stress_MPa[0]) << " → "
        << fmt(d.floor_stress_MPa[1]) << " | " << fmt(d.elastic_J[0]) << " → "
        << fmt(d.elastic_J[1]) << " | " << fmt(d.kinetic_J_max) << " | " << d.reading << " |\n";
    r << "\n";
  }
  if (!s.moduli.empty()) {
    r << "| compression modulus E_s | stress MPa | strain | E_s MPa |\n|---|---|---|---|\n";
    for (const SummaryModulus& m : s.moduli)
      r << "| | " << fmt(m.stress_MPa[0]) << "–" << fmt(m.stress_MPa[1]) << " | "
        << fmt(m.strain[0]) << "–" << fmt(m.strain[1]) << " | " << fmt(m.modulus_MPa) << " |\n";
    r << "\n";
  }
  if (!s.states.empty()) {
    r << "Force chains (particle–particle contacts in compression; strong: |F| above the "
         "strong fraction of the largest force):\n\n"
         "| state | strain | stress MPa | chains | strong | weak | max force N | mean force N | "
         "coordination |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const SummaryState& m : s.states)
      r << "| " << m.state << " | " << fmt(m.strain) << " | " << fmt(m.stress_MPa) << " | "
        << m.force_chains << " | " << m.strong_chains << " | " << m.weak_chains << " | "
        << fmt(m.max_contact_force_N, 4) << " | " << fmt(m.mean_contact_force_N) << " | "
        << fmt(m.coordination_number) << " |\n";
    r << "\n";
  }
  if (!s.states.empty()) {
    r << "Force on particles (over the particles with a contact: |Σ F| is the norm of the "
         "vector sum of a particle's contact forces, about its weight at rest; Σ |F| the sum "
         "of their magnitudes, which grows with the load it carries):\n\n"
         "| state | stress MPa | particles in contact | max abs(Σ F) N | mean abs(Σ F) N | "
         "max Σ abs(F) N | mean Σ abs(F) N |\n|---|---|---|---|---|---|---|\n";
    for (const SummaryState& m : s.states)
      r << "| " << m.state << " | " << fmt(m.stress_MPa) << " | " << m.particles_in_contact << " | "
        << fmt(m.particle_vector_sum_max_N, 4) << " | " << fmt(m.particle_vector_sum_mean_N, 4)
        << " | " << fmt(m.particle_magnitude_sum_max_N, 5) << " | "
        << fmt(m.particle_magnitude_sum_mean_N, 4) << " |\n";
    r << "\n";
  }
  if (!s.table4.empty()) {
    r << "Table 4 (sphere–sphere contacts in compression, as EDEM counts them; strong / weak: "
         "above / below 1/3 of the state's largest particle–particle force, and above / below "
         "the mean force, Radjai et al. 1998):\n\n"
         "| state | stress MPa | strain | contacts | particle pairs | max force N | strong | "
         "weak | strong (mean split) | weak (mean split) |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const SummaryTable4Row& t : s.table4)
      r << "| " << t.point << " | " << fmt(t.stress_MPa) << " | " << fmt(t.strain) << " | "
        << t.contacts << " | " << t.particle_pairs << " | " << fmt(t.max_contact_force_N, 4)
        << " | " << t.strong << " | " << t.weak << " | " << t.strong_mean << " | " << t.weak_mean
        << " |\n";
    r << "\n";
  }
  if (s.study) {
    const SummaryStudy& c = *s.study;
    r << "**Beside the source study** (" << c.source << "); E_R with " << c.denominator
      << ":\n\n| stress MPa | strain (study) | strain (ours) | E_R |\n|---|---|---|---|\n";
    for (const SummaryStudyPoint& p : c.points)
      r << "| " << fmt(p.stress_MPa) << " | " << fmt(p.strain_study) << " | " << fmt(p.strain)
        << " | " << fmt(p.E_R) << " |\n";
    r << "| mean | | | " << fmt(c.mean_E_R)
      << " (the study's own simulation vs lab: " << fmt(c.study_own_mean_E_R) << ") |\n\n";
    r << "| stress MPa | contacts (study) | contacts (ours) | max contact force N (study) | "
         "max contact force N (ours) |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < c.contacts.size() && k < c.max_contact_force_N.size(); ++k)
      r << "| " << fmt(c.contacts[k].stress_MPa) << " | " << fmt(c.contacts[k].study, 6) << " | "
        << fmt(c.contacts[k].ours, 6) << " | " << fmt(c.max_contact_force_N[k].study, 5) << " | "
        << fmt(c.max_contact_force_N[k].ours, 5) << " |\n";
    if (!c.particle_force_N.empty()) {
      r << "\n| stress MPa | force on particles N (study, Fig. 5) | max Σ abs(F) N (ours) | "
           "max abs(Σ F) N (ours) |\n|---|---|---|---|\n";
      for (const SummaryStudyParticleForce& v : c.particle_force_N)
        r << "| " << fmt(v.stress_MPa) << " | " << fmt(v.study, 5) << " | "
          << fmt(v.magnitude_sum_max, 5) << " | " << fmt(v.vector_sum_max, 4) << " |\n";
    }
    r << "\nMotion range (largest displacement of a tracked particle, Fig. 7): upper third "
      << fmt(c.motion_upper_mm) << " mm (study " << fmt(c.motion_upper_study_mm)
      << " mm), lower third " << fmt(c.motion_lower_mm) << " mm (study "
      << fmt(c.motion_lower_study_mm) << " mm).\n";
    r << "\nPorosity (ours; the study gives none): bed " << fmt(c.porosity_bed) << ", final "
      << fmt(c.porosity_final) << ". The curve plot draws the study's points.\n\n";
  }
  if (s.motion_range) {
    const SummaryMotionRange& m = *s.motion_range;
    auto thirds3 = [](const Thirds& t) {
      return fmt(t[0]) + " \\| " + fmt(t[1]) + " \\| " + fmt(t[2]);
    };
    r << "Motion range from seating to the final state, by third of H0 (lower | middle | "
         "upper), of "
      << m.particles << " tracked particles sampled every " << m.interval_steps << " steps ("
      << m.file << ", trajectories.png) and of all particles:\n\n"
      << "| | max displacement mm | mean displacement mm |\n|---|---|---|\n"
      << "| tracked | " << thirds3(m.max_displacement_mm) << " | "
      << thirds3(m.mean_displacement_mm) << " |\n"
      << "| all particles | " << thirds3(m.all_max_displacement_mm) << " | "
      << thirds3(m.all_mean_displacement_mm) << " |\n\n";
  }
  if (!s.motion.empty()) {
    r << "Motion between states (mean displacement / mean angular speed, lower | middle | upper "
         "third):\n\n| from → to | displacement mm | angular speed rad/s |\n|---|---|---|\n";
    auto thirds = [](const Thirds& t) {
      return fmt(t[0]) + " \\| " + fmt(t[1]) + " \\| " + fmt(t[2]);
    };
    for (const SummaryMotion& m : s.motion)
      r << "| " << m.from << " → " << m.to << " | " << thirds(m.mean_displacement_mm) << " | "
        << thirds(m.mean_angular_speed_rad_s) << " |\n";
    r << "\n";
  }
  return r.str();
}

/// report.md: the shape statistics, the templates, the compression results, the pictures.
std::string make_report(const fs::path& out, const std::string& project) {
  std::ostringstream r;
  r << "# gangue run: " << project << "\n\n";
  const core::ShapeLibrary lib = core::read_library(out / "shape" / "library.json");
  r << "## 1. Shape statistics (`shape/`)\n\n";
  r << "Shape ratio by number (";
  for (core::ShapeClass c : core::kShapeClasses)
    r << (c == core::kShapeClasses[0] ? "" : " : ") << core::shape_name(c);
  r << "): ";
  for (int k = 0; k < core::kNumShapeClasses; ++k) r << (k ? " : " : "") << fmt(lib.shape_ratio[k]);
  r << "\n\n";
  r << "| size class | shape | count | L mm | I mm | S mm | elongation I/L | circularity | "
       "roundness |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const core::LibraryEntry& e : lib.entries)
    r << "| " << e.size_class << " | " << core::shape_name(e.shape) << " | " << e.count << " | "
      << fmt(e.mean_L_mm) << " | " << fmt(e.mean_I_mm) << " | " << fmt(e.mean_S_mm) << " | "
      << fmt(e.mean_elongation) << " | " << fmt(e.mean_circularity) << " | "
      << fmt(e.mean_roundness) << " |\n";
  r << "\nOverlays: `shape/overlays/`.\n\n## 2. Clump templates (`clump/`)\n\n";
  if (fs::exists(out / "clump" / "clumps.md")) {
    std::ifstream in(out / "clump" / "clumps.md");
    r << in.rdbuf() << "\n";
  }
  r << "\n## 3. Confined compression (`compress/`)\n\n";
  const fs::path cdir = out / "compress";
  std::vector<std::string> plots;
  if (fs::exists(cdir / "summary.json")) {
    const CompressSummary s = read_compress_summary(cdir / "summary.json");
    r << compression_tables(s);
    if (s.plot_files) plots = *s.plot_files;
    r << "Full summary: `compress/summary.json`; ParaView: `compress/particles.pvd`, "
         "`compress/contacts.pvd`, `compress/walls.pvd`.\n\n";
  }
  for (const std::string& p : plots)
    if (fs::exists(cdir / p)) r << "![" << p << "](compress/" << p << ")\n\n";
  return r.str();
}

/// A project file read and checked: everything the stages need, before any of them runs.
struct Project {
  fs::path file;                           ///< as given
  std::vector<std::string> compress_sets;  ///< --set compress.KEY=V, without "compress."
  std::vector<fs::path> photos;
  bool scaled = false;
  double mm_per_px = 0;
  std::string marker;
  long spheres = 12;
  double accuracy = 0;  ///< clump.accuracy: target IoU in (0, 1); 0 = `spheres` each
  fs::path compress_config;
  std::string density;  ///< the sample material's density [kg/m^3], 17 digits, for the templates
};

/// Reads the project file and checks every stage's settings (photos and scale, clump
/// options, the whole compression config) so that a bad value stops the run before the
/// first stage. \throws ConfigError naming the file, key and value.
Project read_project(const RunArgs& a) {
  Project p;
  p.file = a.project.empty() ? fs::path("samples/run/project.toml") : fs::path(a.project);
  // --set compress.KEY=V goes to the compression config; every other --set to the project.
  std::vector<std::string> project_sets;
  for (const std::string& s : a.common.set)
    if (s.rfind("compress.", 0) == 0 && s.rfind("compress.config", 0) != 0)
      p.compress_sets.push_back(s.substr(9));
    else
      project_sets.push_back(s);
  const Config cfg = Config::load(p.file, project_sets);
  const fs::path base = fs::absolute(p.file).parent_path();
  auto rel = [&](const std::string& f) {
    return fs::path(f).is_absolute() ? fs::path(f) : base / f;
  };
  for (const std::string& ph : cfg.strings("shape.photos")) {
    const fs::path f = rel(ph);
    if (!fs::exists(f)) cfg.fail("shape.photos", "'" + f.string() + "' does not exist");
    p.photos.push_back(f);
  }
  if (p.photos.empty()) cfg.fail("shape.photos", "give at least one photo or folder");
  p.scaled = cfg.has("shape.mm_per_px");
  p.mm_per_px = cfg.number_or("shape.mm_per_px", Unit::kNone, 0.0);
  if (p.scaled && !(p.mm_per_px > 0)) cfg.fail("shape.mm_per_px", "must be > 0 mm per pixel");
  p.marker = cfg.string_or("shape.marker", "");
  if (!p.marker.empty()) {
    if (p.scaled) cfg.fail("shape.marker", "give shape.marker or shape.mm_per_px, not both");
    try {
      shape::parse_scale_marker(p.marker);
    } catch (const std::invalid_argument& e) {
      cfg.fail("shape.marker", e.what());
    }
  }
  p.spheres = cfg.integer_or("clump.spheres", p.spheres);
  if (p.spheres < 1 || p.spheres > 2000) cfg.fail("clump.spheres", "expected 1 to 2000 spheres");
  p.accuracy = cfg.number_or("clump.accuracy", Unit::kNone, 0.0);
  if (cfg.has("clump.accuracy") && !(p.accuracy > 0 && p.accuracy < 1))
    cfg.fail("clump.accuracy",
             "expected a target IoU in (0, 1), got " + std::to_string(p.accuracy));
  p.compress_config = rel(cfg.string("compress.config"));
  if (!fs::exists(p.compress_config))
    cfg.fail("compress.config", "'" + p.compress_config.string() + "' does not exist");
  cfg.check_unused();
  // The compression config as the compress stage will read it, but with its own shape
  // ratio and templates (the library's are known only after the shape stage).
  // The templates carry the sample's material density (sample.material of that config).
  const double rho =
      read_compress_spec(Config::load(p.compress_config, p.compress_sets)).factory.density;
  std::ostringstream density;
  density.precision(17);
  density << rho;
  p.density = density.str();
  return p;
}

/// The stages' record in OUT/manifest.json: which inputs (hash) each stage last finished
/// with, and which one was started and not finished (a compress stage then resumes).
class StageRunner {
 public:
  StageRunner(fs::path out, const fs::path& project, const CommonOptions& common)
      : out_(std::move(out)), path_(out_ / "manifest.json"), common_(common) {
    manifest_ = fs::exists(path_) ? read_json(path_) : json::object();
    const std::string abs = fs::absolute(project).string();
    if (fs::exists(path_) && !common.force && manifest_.value("project", "") != abs)
      throw std::runtime_error(out_.string() + ": holds the results of another project (" +
                               manifest_.value("project", "?") +
                               "); choose another --out or --force");
    manifest_["project"] = abs;
  }

  /// Runs `s` unless it finished before with the same inputs.
  void run(const Stage& s) {
    if (up_to_date(s)) {
      std::cerr << "gangue run: [" << s.name << "] inputs unchanged (" << s.hash << "), skipped\n";
      return;
    }
    // An interrupted compress stage with the same inputs continues from its checkpoint.
    const bool resume = s.name == "compress" && !common_.force &&
                        manifest_.value("started", json::object()).value(s.name, "") == s.hash &&
                        fs::exists(out_ / s.name / "checkpoint.bin");
    manifest_["started"][s.name] = s.hash;
    save();
    if (resume) {
      std::vector<std::string> args = {"compress", "--resume", (out_ / s.name).string()};
      if (common_.threads > 0)
        args.insert(args.end(), {"--threads", std::to_string(common_.threads)});
      std::cerr << "gangue run: [" << s.name
                << "] resuming the interrupted run from its checkpoint\n";
      run_stage_process(s.name, args);
    } else {
      run_stage_process(s.name, s.args);
    }
    manifest_["started"].erase(s.name);
    manifest_["stages"][s.name] = {{"hash", s.hash}, {"args", s.args}};
    save();
  }

 private:
  bool up_to_date(const Stage& s) const {
    return !common_.force && manifest_.contains("stages") && manifest_["stages"].contains(s.name) &&
           manifest_["stages"][s.name].value("hash", "") == s.hash && fs::exists(out_ / s.name);
  }
  void save() const { write_file_atomic(path_, manifest_.dump(2) + "\n"); }

  fs::path out_, path_;
  const CommonOptions& common_;
  json manifest_;
};

Stage shape_stage(const Project& p, const fs::path& out) {
  Stage shape{"shape", "", {"shape"}};
  for (const fs::path& f : p.photos) shape.args.push_back(f.string());
  shape.args.insert(shape.args.end(), {"--out", (out / "shape").string(), "--force"});
  if (p.scaled) shape.args.insert(shape.args.end(), {"--mm-per-px", std::to_string(p.mm_per_px)});
  if (!p.marker.empty()) shape.args.insert(shape.args.end(), {"--marker", p.marker});
  Hash h;
  for (const fs::path& f : p.photos) h.add_tree(f);
  for (const std::string& x : shape.args) h.add(x);
  shape.hash = h.hex();
  return shape;
}

/// One clump template per (size class, shape class) of the library.
Stage clump_stage(const Project& p, const fs::path& out) {
  const fs::path library = out / "shape" / "library.json";
  Stage clump{"clump",
              "",
              {"clump", "--library", library.string(), "--spheres", std::to_string(p.spheres),
               "--density", p.density, "--out", (out / "clump").string(), "--force", "--quiet"}};
  if (p.accuracy > 0) {
    std::ostringstream a;
    a.precision(17);
    a << p.accuracy;
    clump.args.insert(clump.args.end(), {"--accuracy", a.str()});
  }
  Hash h;
  h.add_file(library);
  for (const std::string& x : clump.args) h.add(x);
  clump.hash = h.hex();
  return clump;
}

Stage compress_stage(const Project& p, const fs::path& out, const CommonOptions& common) {
  // The template library: per sieve class its measured shape ratio and its cells'
  // templates; the library's totals where a sieve class was not measured.
  const fs::path templates = out / "clump" / "templates.json";
  const core::TemplateLibrary tlib = core::read_template_library(templates);
  if (tlib.cells.empty())
    throw std::runtime_error(templates.string() +
                             ": no cell has a clump template; the compress stage needs at least "
                             "one (see " +
                             (out / "shape" / "report.json").string() + ": were particles found?)");
  Stage compress{"compress",
                 "",
                 {"compress", p.compress_config.string(), "--out", (out / "compress").string(),
                  "--force", "--seed", std::to_string(common.seed), "--set",
                  "shapes.templates=\"" + templates.string() + "\""}};
  for (const std::string& s : p.compress_sets)
    compress.args.insert(compress.args.end(), {"--set", s});
  if (common.threads > 0)
    compress.args.insert(compress.args.end(), {"--threads", std::to_string(common.threads)});
  Hash h;
  h.add_file(p.compress_config);
  h.add_file(templates);
  for (const core::TemplateCell& c : tlib.cells)
    for (const core::TemplateEntry& e : c.templates) h.add_file(templates.parent_path() / e.file);
  for (const std::string& x : compress.args) h.add(x);
  compress.hash = h.hex();
  return compress;
}

void run_project(const RunArgs& a) {
  apply_threads(a.common.threads);
  const Project p = read_project(a);
  const fs::path out = fs::absolute(a.common.out);
  prepare_output_dir(out, true);  // stages decide themselves what to redo (manifest)
  StageRunner stages(out, p.file, a.common);
  stages.run(shape_stage(p, out));
  stages.run(clump_stage(p, out));
  stages.run(compress_stage(p, out, a.common));
  write_file_atomic(out / "report.md", make_report(out, p.file.string()));
  std::cout << "gangue run: done; report in " << (out / "report.md").string() << "\n";
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "photographs -> shape library -> clump templates -> compression test -> report");
  cmd->add_option("project", args->project,
                  "project file (TOML, docs/run.md); default: the samples")
      ->check(CLI::ExistingFile);
  add_common_options(*cmd, args->common, "out/run", R"(compress.compression.rate="0.05 m/s")");
  cmd->callback([args] { run_project(*args); });
}

}  // namespace pipelines

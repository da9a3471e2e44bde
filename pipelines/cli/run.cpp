// gangue run [PROJECT.toml]: photographs -> shape library -> clump templates -> compression
// test -> report.md, each stage in its own subfolder and skipped when its inputs are unchanged.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cmath>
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
#include "pipelines/common/config.hpp"
#include "pipelines/common/hash.hpp"
#include "pipelines/common/output.hpp"
#include "shape/scale.hpp"

extern char** environ;

namespace pipelines {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// The running stage's process: SIGINT / SIGTERM reaching `gangue run` are passed on to it
// once (it runs in its own process group, so a Ctrl-C from the terminal reaches it only
// through us and the compress stage gets exactly one request to checkpoint and stop).
volatile pid_t g_child = 0;

extern "C" void forward_signal(int sig) {
  if (g_child > 0) kill(g_child, sig);
}

/// Runs this executable with `args` (a subcommand) and waits; throws naming the stage.
void run_self(const std::string& stage, const std::vector<std::string>& args) {
  std::vector<std::string> full = {fs::read_symlink("/proc/self/exe").string()};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cerr << "gangue run: [" << stage << "] gangue";
  for (std::size_t i = 1; i < full.size(); ++i) std::cerr << " " << full[i];
  std::cerr << "\n";
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = forward_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  int status = 0;
  if (rc == 0) {
    g_child = pid;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    g_child = 0;
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (rc != 0) throw std::runtime_error("gangue run: cannot start the " + stage + " stage");
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (code == 128 + SIGINT || code == 128 + SIGTERM)
    throw CommandExit("run: the " + stage + " stage was interrupted" +
                          (stage == "compress"
                               ? "; its checkpoint is kept: run the same gangue run again to "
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
std::string compression_tables(const json& s) {
  std::ostringstream r;
  auto num = [](const json& o, const char* k) {
    return o.is_object() && o.contains(k) && o.at(k).is_number() ? o.at(k).get<double>() : NAN;
  };
  const json none = json::object();
  const json& sample = s.contains("sample") ? s.at("sample") : none;
  const json& bed = s.contains("bed") ? s.at("bed") : none;
  const json& load = s.contains("loading") ? s.at("loading") : none;
  r << "**Sample**: " << sample.value("particles", 0) << " particles (" << sample.value("spheres", 0)
    << " spheres), " << fmt(num(sample, "mass_kg")) << " kg, mean sieve size "
    << fmt(num(sample, "mean_size_mm")) << " mm, longest particle "
    << fmt(num(sample, "largest_length_mm")) << " mm.\n\n";
  if (sample.contains("shape_count")) {
    r << "| shape |";
    for (core::ShapeClass c : core::kShapeClasses) r << " " << core::shape_name(c) << " |";
    r << "\n|---|";
    for (int k = 0; k < core::kNumShapeClasses; ++k) r << "---|";
    r << "\n| particles |";
    for (core::ShapeClass c : core::kShapeClasses)
      r << " " << sample.at("shape_count").value(core::to_string(c), 0) << " |";
    r << "\n\n";
  }
  if (sample.contains("cells") && sample.at("cells").is_array() && !sample.at("cells").empty()) {
    // Per sieve class x shape class: what the factory drew, from which templates, and the
    // fallback it took where the library measured nothing (particle_factory.hpp).
    r << "| sieve mm | shape | target share | particles | templates | fallback |\n"
         "|---|---|---|---|---|---|\n";
    for (const json& c : sample.at("cells")) {
      const json range = c.value("sieve_mm", json::array());
      std::string names;
      for (const json& t : c.value("templates", json::array()))
        names += (names.empty() ? "" : ", ") + t.value("name", std::string()) + " × " +
                 std::to_string(t.value("count", 0));
      r << "| " << (range.size() == 2 ? fmt(range[0].get<double>()) + "–" +
                                             fmt(range[1].get<double>())
                                       : std::string("?"))
        << " | " << c.value("shape", "") << " | " << fmt(num(c, "target_ratio")) << " | "
        << c.value("count", 0) << " | " << names << " | "
        << (c.value("fallback", std::string()).empty() ? "–" : c.value("fallback", std::string()))
        << " |\n";
    }
    r << "\n";
  }
  r << "| resolved sizes mm | Talbol class % | target kg | resolved kg | % of sample | particles |\n"
       "|---|---|---|---|---|---|\n";
  for (const json& c : sample.value("classes", json::array())) {
    const json range = c.value("resolved_mm", json::array());
    const bool empty = c.value("count", 0) == 0;
    r << "| "
      << (range.size() == 2 && !empty
              ? fmt(range[0].get<double>()) + "–" + fmt(range[1].get<double>())
              : std::string("(not resolved)"))
      << " | " << fmt(num(c, "table_percent"), 4) << " | " << fmt(num(c, "target_kg")) << " | "
      << fmt(num(c, "mass_kg")) << " | " << fmt(num(c, "percent"), 4) << " | "
      << c.value("count", 0) << " |\n";
  }
  r << "\n**Bed after deposition**: height " << fmt(num(bed, "height_mm")) << " mm (highest top "
    << fmt(num(bed, "top_max_mm")) << " mm), porosity " << fmt(num(bed, "porosity")) << ", dry density "
    << fmt(num(bed, "dry_density_kg_m3"), 4) << " kg/m³, settled after "
    << fmt(num(bed, "deposition_time_s")) << " s simulated.\n\n";
  r << "**Loading**: " << load.value("stop_reason", "") << "; final stress "
    << fmt(num(load, "final_stress_MPa")) << " MPa at strain " << fmt(num(load, "final_strain"))
    << ", final porosity " << fmt(num(load, "final_porosity")) << ", platen at "
    << fmt(num(load, "rate_m_s")) << " m/s from H0 = " << fmt(num(load, "initial_height_mm"))
    << " mm";
  if (load.contains("quasi_static"))
    r << "; inertial number ≤ " << fmt(num(load.at("quasi_static"), "inertial_number_max"))
      << ", kinetic / elastic energy ≤ "
      << fmt(num(load.at("quasi_static"), "kinetic_elastic_ratio_max"));
  r << ".\n\n";
  if (s.contains("moduli")) {
    r << "| compression modulus E_s | stress MPa | strain | E_s MPa |\n|---|---|---|---|\n";
    for (const json& m : s.at("moduli")) {
      const json st = m.value("stress_MPa", json::array()), sn = m.value("strain", json::array());
      if (st.size() != 2 || sn.size() != 2) continue;
      r << "| | " << fmt(st[0].get<double>()) << "–" << fmt(st[1].get<double>()) << " | "
        << fmt(sn[0].get<double>()) << "–" << fmt(sn[1].get<double>()) << " | "
        << fmt(num(m, "modulus_MPa")) << " |\n";
    }
    r << "\n";
  }
  if (s.contains("states")) {
    r << "Force chains (particle–particle contacts in compression; strong: |F| above the "
         "strong fraction of the largest force):\n\n"
         "| state | strain | stress MPa | chains | strong | weak | max force N | mean force N | "
         "coordination |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const json& m : s.at("states"))
      r << "| " << m.value("state", "") << " | " << fmt(num(m, "strain")) << " | "
        << fmt(num(m, "stress_MPa")) << " | " << m.value("force_chains", 0) << " | "
        << m.value("strong_chains", 0) << " | " << m.value("weak_chains", 0) << " | "
        << fmt(num(m, "max_contact_force_N"), 4) << " | " << fmt(num(m, "mean_contact_force_N"))
        << " | " << fmt(num(m, "coordination_number")) << " |\n";
    r << "\n";
  }
  if (s.contains("motion")) {
    r << "Motion between states (mean displacement / mean angular speed, lower | middle | upper "
         "third):\n\n| from → to | displacement mm | angular speed rad/s |\n|---|---|---|\n";
    for (const json& m : s.at("motion")) {
      auto thirds = [&](const char* k) {
        const json& t = m.contains(k) ? m.at(k) : json::object();
        return fmt(num(t, "lower")) + " \\| " + fmt(num(t, "middle")) + " \\| " +
               fmt(num(t, "upper"));
      };
      r << "| " << m.value("from", "") << " → " << m.value("to", "") << " | "
        << thirds("mean_displacement_mm") << " | " << thirds("mean_angular_speed_rad_s") << " |\n";
    }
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
  r << "| size class | shape | count | L mm | I mm | S mm | elongation I/L | circularity | roundness |\n"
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
  json plots = json::array();
  if (fs::exists(cdir / "summary.json")) {
    const json s = read_json(cdir / "summary.json");
    r << compression_tables(s);
    if (s.contains("files") && s.at("files").contains("plots")) plots = s.at("files").at("plots");
    r << "Full summary: `compress/summary.json`; ParaView: `compress/particles.pvd`, "
         "`compress/contacts.pvd`, `compress/walls.pvd`.\n\n";
  }
  for (const json& p : plots)
    if (p.is_string() && fs::exists(cdir / p.get<std::string>()))
      r << "![" << p.get<std::string>() << "](compress/" << p.get<std::string>() << ")\n\n";
  return r.str();
}

void run_project(const RunArgs& a) {
  apply_threads(a.common.threads);
  fs::path project = a.project;
  if (project.empty()) project = "samples/run/project.toml";
  // --set compress.KEY=V goes to the compression config; every other --set to the project.
  std::vector<std::string> project_sets, compress_sets;
  for (const std::string& s : a.common.set)
    (s.rfind("compress.", 0) == 0 && s.rfind("compress.config", 0) != 0 ? compress_sets : project_sets)
        .push_back(s);
  const Config cfg = Config::load(project, project_sets);
  const fs::path base = fs::absolute(project).parent_path();
  auto rel = [&](const std::string& p) { return fs::path(p).is_absolute() ? fs::path(p) : base / p; };

  // --- read and check everything first --------------------------------------------------
  std::vector<fs::path> photos;
  for (const std::string& p : cfg.strings("shape.photos")) {
    const fs::path f = rel(p);
    if (!fs::exists(f)) cfg.fail("shape.photos", "'" + f.string() + "' does not exist");
    photos.push_back(f);
  }
  if (photos.empty()) cfg.fail("shape.photos", "give at least one photo or folder");
  const bool scaled = cfg.has("shape.mm_per_px");
  const double mm_per_px = cfg.number_or("shape.mm_per_px", Unit::kNone, 0.0);
  if (scaled && !(mm_per_px > 0)) cfg.fail("shape.mm_per_px", "must be > 0 mm per pixel");
  const std::string marker = cfg.string_or("shape.marker", "");
  if (!marker.empty()) {
    if (scaled) cfg.fail("shape.marker", "give shape.marker or shape.mm_per_px, not both");
    try {
      shape::parse_scale_marker(marker);
    } catch (const std::invalid_argument& e) {
      cfg.fail("shape.marker", e.what());
    }
  }
  const long spheres = cfg.integer_or("clump.spheres", 12);
  if (spheres < 1 || spheres > 2000) cfg.fail("clump.spheres", "expected 1 to 2000 spheres");
  const fs::path compress_cfg = rel(cfg.string("compress.config"));
  if (!fs::exists(compress_cfg)) cfg.fail("compress.config", "'" + compress_cfg.string() + "' does not exist");
  cfg.check_unused();

  const fs::path out = fs::absolute(a.common.out);
  prepare_output_dir(out, true);  // stages decide themselves what to redo (manifest)
  const fs::path manifest_path = out / "manifest.json";
  json manifest = fs::exists(manifest_path) ? read_json(manifest_path) : json::object();
  if (fs::exists(manifest_path) && !a.common.force && manifest.value("project", "") != fs::absolute(project).string())
    throw std::runtime_error(out.string() + ": holds the results of another project (" +
                             manifest.value("project", "?") + "); choose another --out or --force");
  manifest["project"] = fs::absolute(project).string();
  const std::string seed = std::to_string(a.common.seed);

  auto up_to_date = [&](const Stage& s) {
    return !a.common.force && manifest.contains("stages") && manifest["stages"].contains(s.name) &&
           manifest["stages"][s.name].value("hash", "") == s.hash && fs::exists(out / s.name);
  };
  auto finish = [&](const Stage& s) {
    manifest["stages"][s.name] = {{"hash", s.hash}, {"args", s.args}};
    write_file_atomic(manifest_path, manifest.dump(2) + "\n");
  };
  auto run_stage = [&](Stage s) {
    if (up_to_date(s)) {
      std::cerr << "gangue run: [" << s.name << "] inputs unchanged (" << s.hash << "), skipped\n";
      return;
    }
    // An interrupted compress stage with the same inputs continues from its checkpoint.
    const bool resume = s.name == "compress" && !a.common.force &&
                        manifest.value("started", json::object()).value(s.name, "") == s.hash &&
                        fs::exists(out / s.name / "checkpoint.bin");
    manifest["started"][s.name] = s.hash;
    write_file_atomic(manifest_path, manifest.dump(2) + "\n");
    if (resume) {
      std::vector<std::string> args = {"compress", "--resume", (out / s.name).string()};
      if (a.common.threads > 0) args.insert(args.end(), {"--threads", std::to_string(a.common.threads)});
      std::cerr << "gangue run: [" << s.name << "] resuming the interrupted run from its checkpoint\n";
      run_self(s.name, args);
    } else {
      run_self(s.name, s.args);
    }
    manifest["started"].erase(s.name);
    finish(s);
  };

  // 1. shape
  Stage shape{"shape", "", {"shape"}};
  for (const fs::path& p : photos) shape.args.push_back(p.string());
  shape.args.insert(shape.args.end(), {"--out", (out / "shape").string(), "--force"});
  if (scaled) shape.args.insert(shape.args.end(), {"--mm-per-px", std::to_string(mm_per_px)});
  if (!marker.empty()) shape.args.insert(shape.args.end(), {"--marker", marker});
  {
    Hash h;
    for (const fs::path& p : photos) h.add_tree(p);
    for (const std::string& x : shape.args) h.add(x);
    shape.hash = h.hex();
  }
  run_stage(shape);

  // 2. clump: one template per (size class, shape class) of the library.
  const fs::path library = out / "shape" / "library.json";
  Stage clump{"clump", "", {"clump", "--library", library.string(), "--spheres", std::to_string(spheres),
                            "--out", (out / "clump").string(), "--force", "--quiet"}};
  {
    Hash h;
    h.add_file(library);
    for (const std::string& x : clump.args) h.add(x);
    clump.hash = h.hex();
  }
  run_stage(clump);

  // 3. compress with the template library: per sieve class its measured shape ratio and
  //    its cells' templates; the library's totals where a sieve class was not measured.
  const fs::path templates = out / "clump" / "templates.json";
  const core::TemplateLibrary tlib = core::read_template_library(templates);
  if (tlib.cells.empty())
    throw std::runtime_error(templates.string() +
                             ": no cell has a clump template; the compress stage needs at least "
                             "one (see " + (out / "shape" / "report.json").string() +
                             ": were particles found?)");
  Stage compress{"compress", "", {"compress", compress_cfg.string(), "--out", (out / "compress").string(),
                                  "--force", "--seed", seed, "--set",
                                  "shapes.templates=\"" + templates.string() + "\""}};
  for (const std::string& s : compress_sets) compress.args.insert(compress.args.end(), {"--set", s.substr(9)});
  if (a.common.threads > 0) compress.args.insert(compress.args.end(), {"--threads", std::to_string(a.common.threads)});
  {
    Hash h;
    h.add_file(compress_cfg);
    h.add_file(templates);
    for (const core::TemplateCell& c : tlib.cells)
      for (const core::TemplateEntry& e : c.templates) h.add_file(templates.parent_path() / e.file);
    for (const std::string& x : compress.args) h.add(x);
    compress.hash = h.hex();
  }
  run_stage(compress);

  // 4. report
  write_file_atomic(out / "report.md", make_report(out, project.string()));
  std::cout << "gangue run: done; report in " << (out / "report.md").string() << "\n";
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "photographs -> shape library -> clump templates -> compression test -> report");
  cmd->add_option("project", args->project, "project file (TOML, docs/run.md); default: the samples")
      ->check(CLI::ExistingFile);
  add_common_options(*cmd, args->common, "out/run");
  cmd->callback([args] { run_project(*args); });
}

}  // namespace pipelines

// gangue clump: surfaces (a mesh file, a parametric class, or a shape library) -> clump
// templates (JSON for the DEM, LIGGGHTS, EDEM CSV, VTK/OBJ/STL for viewing) and a table.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "clump/clump_template.hpp"
#include "clump/library.hpp"
#include "clump/mesh_io.hpp"
#include "clump/parametric.hpp"
#include "clump/template_io.hpp"
#include "core/file_names.hpp"
#include "core/shape_library.hpp"
#include "core/template_library.hpp"
#include "core/units.hpp"
#include "pipelines/cli/commands.hpp"
#include "pipelines/common/output.hpp"

namespace pipelines {
namespace {

struct ClumpArgs {
  std::vector<std::string> meshes;
  std::string mesh_unit = "mm";
  std::string shape_class;
  std::vector<double> dims_mm;
  std::string library;
  int spheres = 100;
  double accuracy = 0.0;
  double min_radius_ratio = 0.05;
  double max_spill = 0.003;
  int resolution = 0;
  double density = 2700.0;  // the study's gangue (samples/compress); gangue run passes its own
  double rounding = 0.2;
  int prism_sides = 3;
  bool principal_axes = false;
  bool repair = false;
  bool no_metrics = false;
  std::string name;
  CommonOptions common;
  bool quiet = false;
};

// One surface to turn into a template.
struct Job {
  std::string name;
  std::optional<core::TemplateCell> cell;  // the library cell it stands for, if any
  clump::TriMesh mesh;                     // in source units
  clump::TemplateSource source;
  double number_share = 1;  // particles of this shape and size class by number (library count)
  double weight = 1;        // drawing weight within its cell (templates.json)
};

std::string fmt_dims(double L, double I, double S) {
  std::ostringstream o;
  o << L << "x" << I << "x" << S << "mm";
  return o.str();
}

std::vector<Job> collect_jobs(const ClumpArgs& a) {
  std::vector<Job> jobs;
  clump::ParametricOptions po;
  po.rounding = a.rounding;
  po.prism_sides = a.prism_sides;
  clump::RepairOptions ro;
  ro.repair = a.repair;
  const double unit = core::length_unit_to_m(a.mesh_unit);
  for (const std::string& f : a.meshes) {
    Job j;
    j.mesh = clump::load_mesh(f, ro);
    j.name = core::file_stem(a.meshes.size() == 1 && !a.name.empty()
                                 ? a.name
                                 : std::filesystem::path(f).stem().string());
    j.source.kind = "mesh";
    j.source.file = f;
    j.source.mesh_unit = a.mesh_unit;
    j.source.unit_to_m = unit;
    jobs.push_back(std::move(j));
  }
  if (!a.shape_class.empty()) {
    if (a.dims_mm.size() != 3) throw std::invalid_argument("--class needs --dims L,I,S (mm)");
    const clump::ShapeClass cls = clump::parse_shape_class(a.shape_class);
    double d[3] = {a.dims_mm[0], a.dims_mm[1], a.dims_mm[2]};
    std::sort(d, d + 3, std::greater<double>());
    Job j;
    j.mesh = clump::make_parametric_mesh(cls, d[0], d[1], d[2], po);
    j.name = core::file_stem(
        !a.name.empty() ? a.name : clump::to_string(cls) + "_" + fmt_dims(d[0], d[1], d[2]));
    j.source.kind = "parametric";
    j.source.shape_class = clump::to_string(cls);
    j.source.mesh_unit = "mm";
    j.source.unit_to_m = 1e-3;
    jobs.push_back(std::move(j));
  }
  if (!a.library.empty()) {
    // Each cell's measured representatives become surfaces lofted through their plan outline
    // and side silhouette (the study's closed curves stacked into a surface); a cell without
    // measured outlines (unscaled photographs) becomes its class's parametric surface with the
    // cell's dimensions.
    const core::ShapeLibrary lib = core::read_library(a.library);
    const std::size_t before = jobs.size();
    for (const core::LibraryEntry& e : lib.entries) {
      const std::optional<Eigen::Vector3d> d = clump::cell_dimensions_mm(e, a.library);
      if (!d) continue;
      core::TemplateCell cell;
      cell.size_class = e.size_class;
      const int k = lib.size_index(e);
      const std::vector<double>& edges = lib.sieve_edges_mm;
      if (k >= 0) cell.sieve_lo_mm = edges[k], cell.sieve_hi_mm = edges[k + 1];
      if (k == -1 && !edges.empty()) cell.sieve_lo_mm = cell.sieve_hi_mm = edges.back();
      cell.shape = e.shape;
      cell.count = e.count;
      cell.fraction_of_size_class = e.fraction_of_size_class;
      cell.elongation = d->x() / d->y();
      cell.flatness = d->z() / d->y();
      const std::string where =
          a.library + " [" + e.size_class + ", " + clump::to_string(e.shape) + "]";
      const double share = e.count > 0 ? e.count : e.fraction_of_all > 0 ? e.fraction_of_all : 1.0;
      auto add = [&](Job j) {
        j.cell = cell;
        j.source.file = a.library;
        j.source.shape_class = clump::to_string(e.shape);
        j.source.mesh_unit = "mm";
        j.source.unit_to_m = 1e-3;
        j.number_share = share * j.weight;
        jobs.push_back(std::move(j));
      };
      for (std::size_t r = 0; r < e.representatives.size(); ++r) {
        const core::Representative& rep = e.representatives[r];
        Job j;
        j.mesh = clump::validate_mesh(clump::representative_surface(rep, e, a.library),
                                      where + " particle " + std::to_string(rep.particle_id));
        j.name = core::file_stem(e.size_class + "_" + clump::to_string(e.shape) + "_" +
                                 std::to_string(r + 1));
        j.source.kind = "outline";
        j.source.photo = rep.photo;
        j.source.particle_id = rep.particle_id;
        j.source.harmonics = rep.harmonics;
        j.weight = rep.weight;
        add(std::move(j));
      }
      if (e.representatives.empty()) {
        Job j;
        j.mesh = clump::validate_mesh(
            clump::make_parametric_mesh(e.shape, d->x(), d->y(), d->z(), po), where);
        j.name = core::file_stem(e.size_class + "_" + clump::to_string(e.shape));
        j.source.kind = "parametric";
        add(std::move(j));
      }
    }
    if (jobs.size() == before)
      throw std::invalid_argument(a.library +
                                  ": no cell with counted particles and dimensions or indices");
  }
  if (jobs.empty())
    throw std::invalid_argument(
        "gangue clump: give --mesh FILE..., --class NAME --dims L,I,S or --library FILE");
  for (std::size_t i = 0; i < jobs.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (jobs[i].name == jobs[k].name) jobs[i].name += "_" + std::to_string(i);
  return jobs;
}

std::string pct(double x) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << 100 * x << "%";
  return o.str();
}
std::string f3(double x) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << x;
  return o.str();
}

void run_clump(const ClumpArgs& a) {
  apply_threads(a.common.threads);
  if (!a.common.set.empty())
    throw std::invalid_argument("gangue clump: --set is not used (no config file)");
  clump::TemplateOptions to;
  to.density = a.density;
  to.principal_axes = a.principal_axes;
  to.compute_metrics = !a.no_metrics;
  to.fill.n_spheres = a.accuracy > 0 && a.spheres == 100 ? 400 : a.spheres;
  to.fill.target_iou = a.accuracy;
  to.fill.min_radius_ratio = a.min_radius_ratio;
  to.fill.max_spill = a.max_spill;
  to.fill.resolution = a.resolution;
  to.metrics.seed = a.common.seed;
  clump::validate(to.fill);
  // Read and check every input before anything is written.
  std::vector<Job> jobs = collect_jobs(a);
  prepare_output_dir(a.common.out, a.common.force);
  std::ostringstream table;
  table << "| template | source | unit | faces | N | r_min/r_max | V_clump/V_mesh | IoU | spill | "
           "uncovered | "
           "Hausdorff/d_eq | mean dev/d_eq | inertia err (same rho) | inertia err (mass-matched) | "
           "sphericity mesh / clump | build s |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json summary = nlohmann::json::array();
  // Every template gets its own LIGGGHTS type and prime seed, so that any of the single
  // *_liggghts.in files can be included together, and liggghts_templates.in holds them all.
  const std::vector<long long> seeds =
      clump::liggghts_seeds(15485863, static_cast<int>(jobs.size()));
  std::vector<clump::ClumpTemplate> templates;
  templates.reserve(jobs.size());
  core::TemplateLibrary tlib;  // templates.json, for --library
  if (!a.library.empty()) {
    tlib.library = a.library;
    tlib.shape_ratio = core::read_library(a.library).shape_ratio;
  }
  for (Job& j : jobs) {
    to.name = j.name;
    const clump::ClumpTemplate& t =
        templates.emplace_back(clump::build_template(j.mesh, j.source, to));
    const std::size_t k = templates.size() - 1;
    const std::filesystem::path& out = a.common.out;
    write_file_atomic(out / (j.name + ".json"), core::template_to_json(clump::to_record(t)));
    write_file_atomic(out / (j.name + "_liggghts_spheres.txt"),
                      clump::template_to_liggghts_spheres(t));
    write_file_atomic(out / (j.name + "_liggghts.in"),
                      clump::template_to_liggghts_fix(t, j.name + "_liggghts_spheres.txt",
                                                      {static_cast<int>(k) + 1, seeds[k], 1}));
    write_file_atomic(out / (j.name + "_edem.csv"), clump::template_to_csv(t));
    write_file_atomic(out / (j.name + "_clump.vtk"), clump::template_to_vtk(t));
    write_file_atomic(out / (j.name + "_clump.obj"), clump::template_to_obj(t));
    // The source surface in the template's body frame and metres, for overlaying.
    const clump::TriMesh body = clump::transformed(
        clump::transformed(j.mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
                           t.source.unit_to_m),
        clump::to_eigen(t.source.rotation), clump::to_eigen(t.source.origin_m), 1.0);
    write_file_atomic(out / (j.name + "_surface.stl"), clump::encode_mesh(body, "stl"));
    const clump::ClumpMetrics& m = t.metrics;
    table << "| " << j.name << " | " << t.source.kind << " | " << t.source.mesh_unit << " | "
          << t.source.n_faces << " | " << t.spheres.size() << " | ";
    if (t.has_metrics)
      table << f3(m.r_min / m.r_max) << " | " << f3(m.volume_ratio) << " | " << f3(m.iou) << " | "
            << pct(m.spill) << " | " << pct(m.uncovered) << " | " << f3(m.hausdorff) << " | "
            << f3(m.mean_dev_mesh_to_clump) << " | " << pct(m.inertia_error_same_density) << " | "
            << pct(m.inertia_error_mass_matched) << " | " << f3(m.sphericity_mesh) << " / "
            << f3(m.sphericity_clump);
    else
      table << "| | | | | | | | | ";
    table << " | " << std::setprecision(3) << t.build_seconds << " |\n";
    summary.push_back({{"name", j.name},
                       {"template", j.name + ".json"},
                       {"spheres", t.spheres.size()},
                       {"iou", t.has_metrics ? m.iou : t.fill.grid_iou},
                       {"build_seconds", t.build_seconds},
                       {"metrics_seconds", t.metrics_seconds}});
    if (j.cell) {
      core::TemplateEntry e;
      e.file = j.name + ".json";
      e.weight = j.weight;
      e.kind = t.source.kind;
      e.photo = t.source.photo;
      e.particle_id = t.source.particle_id;
      e.harmonics = t.source.harmonics;
      e.n_spheres = static_cast<int>(t.spheres.size());
      e.iou = t.has_metrics ? m.iou : t.fill.grid_iou;
      // A cell's representatives follow one another: they share its record.
      if (tlib.cells.empty() || tlib.cells.back().size_class != j.cell->size_class ||
          tlib.cells.back().shape != j.cell->shape)
        tlib.cells.push_back(*j.cell);
      tlib.cells.back().templates.push_back(e);
    }
    if (!a.quiet)
      std::cerr << "gangue clump: " << j.name << ": " << t.spheres.size() << " spheres, IoU "
                << f3(t.has_metrics ? m.iou : t.fill.grid_iou) << " in " << std::setprecision(3)
                << t.build_seconds << " s\n";
  }
  std::vector<clump::LiggghtsSetMember> set;
  for (std::size_t k = 0; k < jobs.size(); ++k)
    set.push_back({&templates[k], jobs[k].name + "_liggghts_spheres.txt", jobs[k].number_share});
  // The set's seeds follow the single files' (the same templates, the same seeds).
  write_file_atomic(a.common.out / "liggghts_templates.in", clump::liggghts_template_set(set));
  if (!a.library.empty())
    write_file_atomic(a.common.out / "templates.json", core::template_library_to_json(tlib));
  write_file_atomic(a.common.out / "clumps.md", table.str());
  write_file_atomic(a.common.out / "summary.json", summary.dump(2) + "\n");
  if (!a.quiet) std::cout << table.str();
}

}  // namespace

void register_clump_command(CLI::App& app) {
  auto a = std::make_shared<ClumpArgs>();
  CLI::App* cmd = app.add_subcommand("clump",
                                     "fill particle surfaces (mesh files, a class with dimensions, "
                                     "or a shape library) with spheres");
  cmd->add_option("--mesh", a->meshes, "surface mesh files (STL, OBJ, PLY, OFF, any assimp format)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mesh-unit", a->mesh_unit,
                  "length unit of the mesh files: m, cm, mm, um, in, ft, unitless")
      ->capture_default_str();
  cmd->add_option("--class", a->shape_class, "parametric class: " + core::shape_class_list());
  cmd->add_option("--dims", a->dims_mm, "L,I,S of --class [mm]")->delimiter(',')->expected(3);
  cmd->add_option("--library", a->library, "library.json from gangue shape")
      ->check(CLI::ExistingFile);
  cmd->add_option("-n,--spheres", a->spheres, "spheres per template (the maximum with --accuracy)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--accuracy", a->accuracy,
                  "target IoU in (0, 1): use the fewest spheres reaching it");
  cmd->add_option("--min-radius-ratio", a->min_radius_ratio,
                  "no sphere smaller than this times the largest")
      ->capture_default_str();
  cmd->add_option("--max-spill", a->max_spill,
                  "clump volume allowed outside the surface (fraction)")
      ->capture_default_str();
  cmd->add_option("--resolution", a->resolution,
                  "fill grid voxels along the longest side (0 = automatic)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--density", a->density,
                  "particle material density [kg/m^3] (gangue run: the compress config's)")
      ->capture_default_str();
  cmd->add_option("--rounding", a->rounding, "parametric edge rounding, fraction of S/2 in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--prism-sides", a->prism_sides, "sides of the prism's cross-section")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000));
  cmd->add_option("--name", a->name, "template name (one input only)");
  cmd->add_flag("--principal-axes", a->principal_axes,
                "rotate the body frame onto the principal axes");
  cmd->add_flag("--repair", a->repair,
                "try CGAL repairs (holes, orientation, debris) on bad meshes");
  cmd->add_flag("--no-metrics", a->no_metrics, "skip the quality metrics (faster)");
  add_common_options(*cmd, a->common, "out/clump");
  cmd->add_flag("-q,--quiet", a->quiet, "no table or progress output");
  cmd->callback([a] { run_clump(*a); });
}

}  // namespace pipelines

// gangue clump: surfaces (a mesh file, a parametric class, or a shape library) -> clump
// templates (JSON for the DEM, LIGGGHTS, EDEM CSV, VTK/OBJ/STL for viewing) and a table.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "clump/clump_template.hpp"
#include "clump/library.hpp"
#include "clump/mesh_io.hpp"
#include "clump/parametric.hpp"
#include "clump/template_io.hpp"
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
  double density = 2650.0;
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
  clump::TriMesh mesh;  // in source units
  clump::TemplateSource source;
};

std::string sanitize(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return s;
}

std::string fmt_dims(double L, double I, double S) {
  std::ostringstream o;
  o << L << "x" << I << "x" << S << "mm";
  return o.str();
}

// Plan outline [mm] turned onto its principal axis and scaled to L x I; side silhouette
// L x S of the class (ellipse, taper for the cone, rounded rectangle otherwise).
clump::TriMesh mesh_from_outline(const Eigen::MatrixX2d& outline, clump::ShapeClass cls, double L,
                                 double I, double S) {
  Eigen::MatrixX2d p = outline.rowwise() - outline.colwise().mean();
  const Eigen::Matrix2d cov = p.transpose() * p;
  const double angle = 0.5 * std::atan2(2 * cov(0, 1), cov(0, 0) - cov(1, 1));
  Eigen::Matrix2d R;
  R << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle);
  p = (p * R.transpose()).eval();
  const Eigen::RowVector2d lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    p(i, 0) = L * ((p(i, 0) - lo.x()) / (hi.x() - lo.x()) - 0.5);
    p(i, 1) = I * ((p(i, 1) - lo.y()) / (hi.y() - lo.y()) - 0.5);
  }
  const int n = 96;
  Eigen::MatrixX2d side(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n, c = std::cos(t), s = std::sin(t);
    double x = 0.5 * L * c, z = 0.5 * S * s;
    if (cls == clump::ShapeClass::kCone) {
      z *= 0.5 * (1 - c) + 0.05;  // full thickness at the base (x = -L/2), tapering to the apex
    } else if (cls != clump::ShapeClass::kEllipsoid) {
      x = 0.5 * L * std::copysign(std::pow(std::abs(c), 0.25), c);
      z = 0.5 * S * std::copysign(std::pow(std::abs(s), 0.25), s);
    }
    side.row(i) << x, z;
  }
  return clump::loft_silhouettes(p, side, 48, 64);
}

std::vector<Job> collect_jobs(const ClumpArgs& a) {
  std::vector<Job> jobs;
  clump::ParametricOptions po;
  po.rounding = a.rounding;
  po.prism_sides = a.prism_sides;
  clump::RepairOptions ro;
  ro.repair = a.repair;
  const double unit = clump::length_unit_to_m(a.mesh_unit);
  for (const std::string& f : a.meshes) {
    Job j;
    j.mesh = clump::load_mesh(f, ro);
    j.name = sanitize(a.meshes.size() == 1 && !a.name.empty()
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
    j.name = sanitize(!a.name.empty() ? a.name
                                      : clump::to_string(cls) + "_" + fmt_dims(d[0], d[1], d[2]));
    j.source.kind = "parametric";
    j.source.shape_class = clump::to_string(cls);
    j.source.mesh_unit = "mm";
    j.source.unit_to_m = 1e-3;
    jobs.push_back(std::move(j));
  }
  if (!a.library.empty()) {
    for (const clump::LibraryEntry& e : clump::read_shape_library(a.library)) {
      Job j;
      const bool outline = !e.outlines_mm.empty();
      j.mesh = outline ? mesh_from_outline(e.outlines_mm.front(), e.shape, e.L_mm, e.I_mm, e.S_mm)
                       : clump::make_parametric_mesh(e.shape, e.L_mm, e.I_mm, e.S_mm, po);
      j.mesh = clump::validate_mesh(
          j.mesh, a.library + " [" + e.size_class + ", " + clump::to_string(e.shape) + "]");
      j.name = sanitize(e.size_class + "_" + clump::to_string(e.shape));
      j.source.kind =
          outline ? "library outline (plan + side silhouettes)" : "library (parametric)";
      j.source.file = a.library;
      j.source.shape_class = clump::to_string(e.shape);
      j.source.mesh_unit = "mm";
      j.source.unit_to_m = 1e-3;
      jobs.push_back(std::move(j));
    }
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
  for (Job& j : jobs) {
    to.name = j.name;
    const clump::ClumpTemplate t = clump::build_template(j.mesh, j.source, to);
    const std::filesystem::path& out = a.common.out;
    write_file_atomic(out / (j.name + ".json"), clump::template_to_json(t));
    write_file_atomic(out / (j.name + "_liggghts_spheres.txt"),
                      clump::template_to_liggghts_spheres(t));
    write_file_atomic(out / (j.name + "_liggghts.in"),
                      clump::template_to_liggghts_fix(t, j.name + "_liggghts_spheres.txt"));
    write_file_atomic(out / (j.name + "_edem.csv"), clump::template_to_csv(t));
    write_file_atomic(out / (j.name + "_clump.vtk"), clump::template_to_vtk(t));
    write_file_atomic(out / (j.name + "_clump.obj"), clump::template_to_obj(t));
    // The source surface in the template's body frame and metres, for overlaying.
    const clump::TriMesh body =
        clump::transformed(clump::transformed(j.mesh, Eigen::Matrix3d::Identity(),
                                              Eigen::Vector3d::Zero(), t.source.unit_to_m),
                           t.source.rotation, t.source.origin_m, 1.0);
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
    if (!a.quiet)
      std::cerr << "gangue clump: " << j.name << ": " << t.spheres.size() << " spheres, IoU "
                << f3(t.has_metrics ? m.iou : t.fill.grid_iou) << " in " << std::setprecision(3)
                << t.build_seconds << " s\n";
  }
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
  cmd->add_option("--class", a->shape_class,
                  "parametric class: cone, prism, ellipsoid, sheet, cylinder");
  cmd->add_option("--dims", a->dims_mm, "L,I,S of --class [mm]")->delimiter(',')->expected(3);
  cmd->add_option("--library", a->library, "library.json from gangue shape")
      ->check(CLI::ExistingFile);
  cmd->add_option("-n,--spheres", a->spheres, "spheres per template (the maximum with --accuracy)")
      ->capture_default_str();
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
      ->capture_default_str();
  cmd->add_option("--density", a->density, "particle density [kg/m^3]")->capture_default_str();
  cmd->add_option("--rounding", a->rounding, "parametric edge rounding, fraction of S/2 in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--prism-sides", a->prism_sides, "sides of the prism's cross-section")
      ->capture_default_str();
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

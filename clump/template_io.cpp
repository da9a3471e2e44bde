#include "clump/template_io.hpp"

#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace clump {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json mat(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return j;
}

std::ostringstream precise() {
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10);
  return s;
}

}  // namespace

std::string template_to_json(const ClumpTemplate& t) {
  nlohmann::ordered_json j;
  j["format"] = "gangue-clump-template";
  j["version"] = 1;
  j["name"] = t.name;
  j["length_unit"] = "m";
  nlohmann::ordered_json spheres = nlohmann::ordered_json::array();
  for (const Sphere& s : t.spheres)
    spheres.push_back({{"center", vec(s.center)}, {"radius", s.radius}});
  j["spheres"] = spheres;
  const MassProperties& m = t.mass;
  j["mass_properties"] = {{"density", t.density},
                          {"volume", m.volume},
                          {"mass", m.mass},
                          {"center_of_mass", vec(m.center_of_mass)},
                          {"inertia", mat(m.inertia)},
                          {"principal_moments", vec(m.principal_moments)},
                          {"principal_axes_columns", mat(m.principal_axes)},
                          {"from", "source surface, divergence theorem (Eberly 2009)"}};
  if (t.has_metrics) {
    const ClumpMetrics& q = t.metrics;
    j["metrics"] = {{"definitions", "clump/README.md#metrics; distances / d_eq"},
                    {"n_spheres", q.n_spheres},
                    {"r_min_m", q.r_min},
                    {"r_max_m", q.r_max},
                    {"r_min_over_r_max", q.r_min / q.r_max},
                    {"d_eq_m", q.d_eq},
                    {"volume_ratio", q.volume_ratio},
                    {"iou", q.iou},
                    {"spill", q.spill},
                    {"uncovered", q.uncovered},
                    {"voxel_error", q.voxel_error},
                    {"voxel_resolution", q.resolution},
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
  j["fill"] = {{"grid_resolution", t.fill.resolution},
               {"candidates", t.fill.n_candidates},
               {"grid_iou", t.fill.grid_iou},
               {"grid_spill", t.fill.grid_spill},
               {"grid_uncovered", t.fill.grid_uncovered},
               {"build_seconds", t.build_seconds}};
  const TemplateSource& s = t.source;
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
  return j.dump(2) + "\n";
}

std::string template_to_liggghts_spheres(const ClumpTemplate& t) {
  auto s = precise();
  for (const Sphere& p : t.spheres)
    s << p.center.x() << " " << p.center.y() << " " << p.center.z() << " " << p.radius << "\n";
  return s.str();
}

std::string template_to_liggghts_fix(const ClumpTemplate& t, const std::string& sphere_file) {
  auto s = precise();
  const Eigen::Matrix3d& I = t.mass.inertia;
  s << "# LIGGGHTS multisphere template '" << t.name << "' written by gangue clump (SI units).\n"
    << "# Mass and inertia are the source surface's (exact), not the sphere union's.\n"
    << "fix pts_" << t.name
    << " all particletemplate/multisphere 15485863 atom_type 1 density constant " << t.density
    << " nspheres " << t.spheres.size() << " ntry 1000000 spheres file " << sphere_file
    << " scale 1.0 type 1 mass " << t.mass.mass << " inertia_tensor " << I(0, 0) << " " << I(0, 1)
    << " " << I(0, 2) << " " << I(1, 1) << " " << I(1, 2) << " " << I(2, 2) << " use_density\n";
  return s.str();
}

std::string template_to_csv(const ClumpTemplate& t) {
  auto s = precise();
  s << "x,y,z,r\n";
  for (const Sphere& p : t.spheres)
    s << p.center.x() << "," << p.center.y() << "," << p.center.z() << "," << p.radius << "\n";
  return s.str();
}

std::string template_to_vtk(const ClumpTemplate& t) {
  auto s = precise();
  const std::size_t n = t.spheres.size();
  s << "# vtk DataFile Version 3.0\nclump " << t.name << " sphere centres [m] with radius\nASCII\n"
    << "DATASET POLYDATA\nPOINTS " << n << " double\n";
  for (const Sphere& p : t.spheres)
    s << p.center.x() << " " << p.center.y() << " " << p.center.z() << "\n";
  s << "VERTICES " << n << " " << 2 * n << "\n";
  for (std::size_t i = 0; i < n; ++i) s << "1 " << i << "\n";
  s << "POINT_DATA " << n << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (const Sphere& p : t.spheres) s << p.radius << "\n";
  return s.str();
}

std::string template_to_obj(const ClumpTemplate& t, int subdivisions) {
  const TriMesh ico = make_icosphere(subdivisions);
  auto s = precise();
  s << "# clump " << t.name << ": " << t.spheres.size() << " spheres as icospheres [m]\n";
  std::size_t base = 1;
  for (std::size_t k = 0; k < t.spheres.size(); ++k) {
    const Sphere& p = t.spheres[k];
    s << "o sphere_" << k << "\n";
    for (Eigen::Index i = 0; i < ico.V.rows(); ++i) {
      const Eigen::Vector3d v = p.center + p.radius * ico.V.row(i).transpose();
      s << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    for (Eigen::Index f = 0; f < ico.F.rows(); ++f)
      s << "f " << base + ico.F(f, 0) << " " << base + ico.F(f, 1) << " " << base + ico.F(f, 2)
        << "\n";
    base += ico.V.rows();
  }
  return s.str();
}

}  // namespace clump

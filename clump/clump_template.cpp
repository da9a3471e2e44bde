#include "clump/clump_template.hpp"

#include <chrono>
#include <stdexcept>

namespace clump {

Eigen::Vector3d to_eigen(const core::Vec3d& v) { return {v[0], v[1], v[2]}; }
Eigen::Matrix3d to_eigen(const core::Mat3d& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m[r][c];
  return e;
}
core::Vec3d to_array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
core::Mat3d to_array(const Eigen::Matrix3d& m) {
  core::Mat3d a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[r][c] = m(r, c);
  return a;
}

core::ClumpTemplateRecord to_record(const ClumpTemplate& t) {
  core::ClumpTemplateRecord r;
  r.name = t.name;
  for (const Sphere& s : t.spheres) r.spheres.push_back({to_array(s.center), s.radius});
  core::TemplateMassProperties m;
  m.density = t.density;
  m.volume = t.mass.volume;
  m.mass = t.mass.mass;
  m.center_of_mass = to_array(t.mass.center_of_mass);
  m.inertia = to_array(t.mass.inertia);
  m.principal_moments = to_array(t.mass.principal_moments);
  m.principal_axes = to_array(t.mass.principal_axes);
  r.mass = m;
  if (t.has_metrics) {
    const ClumpMetrics& q = t.metrics;
    core::TemplateMetrics x;
    x.n_spheres = q.n_spheres;
    x.r_min_m = q.r_min, x.r_max_m = q.r_max, x.d_eq_m = q.d_eq;
    x.volume_ratio = q.volume_ratio, x.iou = q.iou, x.spill = q.spill;
    x.uncovered = q.uncovered, x.voxel_error = q.voxel_error;
    x.voxel_resolution = q.resolution;
    x.mean_dev_mesh_to_clump = q.mean_dev_mesh_to_clump;
    x.max_dev_mesh_to_clump = q.max_dev_mesh_to_clump;
    x.mean_dev_clump_to_mesh = q.mean_dev_clump_to_mesh;
    x.max_dev_clump_to_mesh = q.max_dev_clump_to_mesh;
    x.hausdorff = q.hausdorff;
    x.inertia_error_same_density = q.inertia_error_same_density;
    x.inertia_error_mass_matched = q.inertia_error_mass_matched;
    x.sphericity_mesh = q.sphericity_mesh, x.sphericity_clump = q.sphericity_clump;
    r.metrics = x;
  }
  r.fill = core::TemplateFill{t.fill.resolution, t.fill.n_candidates,   t.fill.grid_iou,
                              t.fill.grid_spill, t.fill.grid_uncovered, t.build_seconds};
  r.source = t.source;
  return r;
}

ClumpTemplate build_template(const TriMesh& mesh, TemplateSource source, const TemplateOptions& o) {
  if (!(o.density > 0))
    throw std::invalid_argument("template '" + o.name + "': density = " +
                                std::to_string(o.density) + " kg/m^3; must be > 0");
  validate(o.fill);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  ClumpTemplate t;
  t.name = o.name;
  t.density = o.density;
  const double s = source.unit_to_m;
  // Mass properties in metres, source orientation.
  TriMesh m = transformed(mesh, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), s);
  const MassProperties mp0 = mesh_mass_properties(m, o.density);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (o.principal_axes) R = mp0.principal_axes.transpose();
  m = transformed(m, R, mp0.center_of_mass, 1.0);
  t.mass = mesh_mass_properties(m, o.density);
  t.mass.center_of_mass.setZero();  // by construction (the residual is rounding)
  source.rotation = to_array(R);
  source.origin_m = to_array(mp0.center_of_mass);
  source.n_faces = static_cast<int>(mesh.F.rows());
  const Eigen::Matrix<double, 2, 3> bb = bounding_box(m);
  Eigen::Vector3d ext = (bb.row(1) - bb.row(0)).transpose();
  std::sort(ext.data(), ext.data() + 3, std::greater<double>());
  source.dimensions_m = to_array(ext);
  t.fill = fill_spheres(m, o.fill);
  t.spheres = t.fill.spheres;
  t.build_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  if (o.compute_metrics) {
    const auto t1 = clock::now();
    t.metrics = clump_metrics(m, t.spheres, o.metrics);
    t.has_metrics = true;
    t.metrics_seconds = std::chrono::duration<double>(clock::now() - t1).count();
  }
  t.source = std::move(source);
  return t;
}

ClumpTemplate make_parametric_template(ShapeClass cls, double L, double I, double S, int n_spheres,
                                       const ParametricOptions& shape, double density) {
  FillOptions fill;
  fill.n_spheres = n_spheres;
  fill.refine_sweeps = 6;
  return make_parametric_template(cls, L, I, S, fill, shape, density);
}

ClumpTemplate make_parametric_template(ShapeClass cls, double L, double I, double S,
                                       const FillOptions& fill, const ParametricOptions& shape,
                                       double density) {
  ParametricOptions so = shape;
  so.n_around = std::min(so.n_around, 48);
  so.subdivisions = std::min(so.subdivisions, 3);
  const TriMesh mesh = make_parametric_mesh(cls, L, I, S, so);
  TemplateSource src;
  src.kind = "parametric";
  src.shape_class = to_string(cls);
  TemplateOptions o;
  o.name = to_string(cls);
  o.density = density;
  o.compute_metrics = false;
  o.fill = fill;
  if (o.fill.resolution == 0) o.fill.resolution = 48;
  return build_template(mesh, src, o);
}

}  // namespace clump

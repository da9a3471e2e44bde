#include "clump/clump_template.hpp"

#include <chrono>
#include <stdexcept>

namespace clump {

double length_unit_to_m(const std::string& u) {
  if (u == "m" || u == "1" || u == "unitless" || u == "none") return 1.0;
  if (u == "cm") return 1e-2;
  if (u == "mm") return 1e-3;
  if (u == "um" || u == "µm") return 1e-6;
  if (u == "in") return 0.0254;
  if (u == "ft") return 0.3048;
  throw std::invalid_argument("length unit '" + u +
                              "': expected m, cm, mm, um, in, ft or unitless");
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
  source.rotation = R;
  source.origin_m = mp0.center_of_mass;
  source.n_faces = static_cast<int>(mesh.F.rows());
  const Eigen::Matrix<double, 2, 3> bb = bounding_box(m);
  Eigen::Vector3d ext = (bb.row(1) - bb.row(0)).transpose();
  std::sort(ext.data(), ext.data() + 3, std::greater<double>());
  source.dimensions_m = ext;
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
  ParametricOptions so = shape;
  so.n_around = std::min(so.n_around, 48);
  so.subdivisions = std::min(so.subdivisions, 3);
  const TriMesh mesh = make_parametric_mesh(cls, L, I, S, so);
  TemplateSource src;
  src.kind = "parametric";
  src.shape_class = to_string(cls);
  src.mesh_unit = "m";
  TemplateOptions o;
  o.name = to_string(cls);
  o.density = density;
  o.compute_metrics = false;
  o.fill.n_spheres = n_spheres;
  o.fill.resolution = 48;
  o.fill.refine_sweeps = 6;
  return build_template(mesh, src, o);
}

}  // namespace clump

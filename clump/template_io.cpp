#include "clump/template_io.hpp"

#include <iomanip>
#include <limits>
#include <sstream>

namespace clump {
namespace {

std::ostringstream precise() {
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10);
  return s;
}

}  // namespace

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

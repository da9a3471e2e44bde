#include "clump/template_io.hpp"

#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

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

namespace {
bool is_prime(long long n) {
  if (n < 2) return false;
  for (long long d = 2; d * d <= n; ++d)
    if (n % d == 0) return false;
  return true;
}
}  // namespace

std::vector<long long> liggghts_seeds(long long from, int n) {
  std::vector<long long> out;
  for (long long p = from; static_cast<int>(out.size()) < n; ++p)
    if (is_prime(p)) out.push_back(p);
  return out;
}

std::string template_to_liggghts_fix(const ClumpTemplate& t, const std::string& sphere_file,
                                     const LiggghtsTemplateId& id) {
  if (id.type < 1 || id.atom_type < 1)
    throw std::invalid_argument("LIGGGHTS template '" + t.name + "': type " +
                                std::to_string(id.type) + " and atom_type " +
                                std::to_string(id.atom_type) + " must be >= 1");
  if (id.seed <= 10000 || !is_prime(id.seed))
    throw std::invalid_argument("LIGGGHTS template '" + t.name + "': seed " +
                                std::to_string(id.seed) + " is not a prime > 10000");
  auto s = precise();
  const Eigen::Matrix3d& I = t.mass.inertia;
  s << "# LIGGGHTS multisphere template '" << t.name << "' written by gangue clump (SI units).\n"
    << "# Mass and inertia are the source surface's (exact), not the sphere union's.\n"
    << "fix pts_" << t.name << " all particletemplate/multisphere " << id.seed << " atom_type "
    << id.atom_type << " density constant " << t.density << " nspheres " << t.spheres.size()
    << " ntry 1000000 spheres file " << sphere_file << " scale 1.0 type " << id.type << " mass "
    << t.mass.mass << " inertia_tensor " << I(0, 0) << " " << I(0, 1) << " " << I(0, 2) << " "
    << I(1, 1) << " " << I(1, 2) << " " << I(2, 2) << " use_density\n";
  return s.str();
}

std::string liggghts_template_set(const std::vector<LiggghtsSetMember>& members,
                                  long long first_seed, int atom_type) {
  if (members.empty()) throw std::invalid_argument("LIGGGHTS template set: no template");
  double total = 0;
  for (const LiggghtsSetMember& m : members) {
    if (!m.t) throw std::invalid_argument("LIGGGHTS template set: a member has no template");
    if (!(m.number_share >= 0))
      throw std::invalid_argument("LIGGGHTS template set: '" + m.t->name + "' has number share " +
                                  std::to_string(m.number_share) + "; shares must be >= 0");
    total += m.number_share * m.t->mass.mass;
  }
  if (!(total > 0))
    throw std::invalid_argument("LIGGGHTS template set: the shares weigh nothing (all zero)");
  const int n = static_cast<int>(members.size());
  const std::vector<long long> seeds = liggghts_seeds(first_seed, n + 1);
  auto s = precise();
  s << "# LIGGGHTS template set written by gangue clump (SI units): " << n
    << " multisphere templates,\n# each with its own type and prime seed, and the distribution "
       "pdd_gangue drawing them by\n# mass fraction (particledistribution/discrete weights are "
       "mass fractions):\n# w = n m / sum(n m) for the number share n and the template mass m.\n"
    << "# Include it after the materials, then insert with 'distributiontemplate pdd_gangue';\n"
    << "# seeds from " << liggghts_seeds(seeds.back() + 1, 1).front() << " on are free.\n";
  std::ostringstream dist;
  dist << std::setprecision(std::numeric_limits<double>::max_digits10);
  dist << "fix pdd_gangue all particledistribution/discrete " << seeds.back() << " " << n;
  for (int k = 0; k < n; ++k) {
    const LiggghtsSetMember& m = members[static_cast<std::size_t>(k)];
    s << "# " << m.t->name << ": number share " << m.number_share << ", mass " << m.t->mass.mass
      << " kg\n";
    std::string fix = template_to_liggghts_fix(
        *m.t, m.sphere_file, {k + 1, seeds[static_cast<std::size_t>(k)], atom_type});
    s << fix.substr(fix.find("fix pts_"));
    dist << " pts_" << m.t->name << " " << m.number_share * m.t->mass.mass / total;
  }
  s << dist.str() << "\n";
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

#include "pipelines/common/vtk_polydata.hpp"

#include <algorithm>

#include "pipelines/common/output.hpp"

namespace pipelines::vtk {

void header(std::ostream& o, long points, long verts, long lines, long polys) {
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
       "byte_order=\"LittleEndian\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"" << verts
    << "\" NumberOfLines=\"" << lines << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys
    << "\">\n";
}

void footer(std::ostream& o) { o << "</Piece>\n</PolyData>\n</VTKFile>\n"; }

void cells(std::ostream& o, const char* tag, std::size_t n, int per) {
  o << "<" << tag << ">\n";
  array(o, "Int32", "connectivity", 1, n * per, [&](std::size_t k) { o << k << ' '; });
  array(o, "Int32", "offsets", 1, n, [&](std::size_t k) { o << (k + 1) * per << ' '; });
  o << "</" << tag << ">\n";
}

void write_spheres_vtp(std::ostream& o, const SphereFrame& f) {
  const std::vector<dem::Vec3>& pos = *f.sphere_pos;
  const std::vector<double>& rad = *f.sphere_radius;
  const std::vector<int32_t>& body = *f.sphere_body;
  const std::size_t n = pos.size();
  header(o, static_cast<long>(n), static_cast<long>(n), 0, 0);
  o << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  array(o, "Float64", "radius", 1, n, [&](std::size_t k) { put(o, rad[k]); });
  array(o, "Int32", "body_id", 1, n, [&](std::size_t k) { o << body[k] << ' '; });
  if (f.body_shape_class)
    array(o, "Int32", "shape_class", 1, n,
          [&](std::size_t k) { o << (*f.body_shape_class)[body[k]] << ' '; });
  array(o, "Float64", "velocity", 3, n, [&](std::size_t k) { vec(o, (*f.body_vel)[body[k]]); });
  array(o, "Float64", "angular_velocity", 3, n,
        [&](std::size_t k) { vec(o, (*f.body_omega)[body[k]]); });
  if (f.body_force)
    array(o, "Float64", "resultant_force", 3, n,
          [&](std::size_t k) { vec(o, (*f.body_force)[body[k]]); });
  o << "</PointData>\n<Points>\n";
  array(o, "Float64", "Points", 3, n, [&](std::size_t k) { vec(o, pos[k]); });
  o << "</Points>\n";
  cells(o, "Verts", n, 1);
  footer(o);
}

void write_contacts_vtp(std::ostream& o, const std::vector<dem::ContactRecord>& contacts,
                        const std::vector<dem::Vec3>& body_pos, double strong_fraction) {
  std::vector<const dem::ContactRecord*> cs;
  double fmax = 0;
  for (const dem::ContactRecord& c : contacts) {
    if (!(c.normal_force > 0)) continue;
    cs.push_back(&c);
    if (c.wall < 0) fmax = std::max(fmax, dem::norm(c.force));
  }
  const std::size_t n = cs.size();
  header(o, static_cast<long>(2 * n), 0, static_cast<long>(n), 0);
  o << "<CellData Scalars=\"force_N\">\n";
  array(o, "Float64", "force_N", 1, n, [&](std::size_t k) { put(o, dem::norm(cs[k]->force)); });
  array(o, "Float64", "normal_force_N", 1, n, [&](std::size_t k) { put(o, cs[k]->normal_force); });
  array(o, "Float64", "force", 3, n, [&](std::size_t k) { vec(o, cs[k]->force); });
  array(o, "Int32", "strong", 1, n, [&](std::size_t k) {
    o << (cs[k]->wall < 0 && dem::norm(cs[k]->force) > strong_fraction * fmax ? 1 : 0) << ' ';
  });
  array(o, "Int32", "wall", 1, n, [&](std::size_t k) { o << cs[k]->wall << ' '; });
  o << "</CellData>\n<Points>\n";
  array(o, "Float64", "Points", 3, 2 * n, [&](std::size_t k) {
    const dem::ContactRecord& c = *cs[k / 2];
    if (k % 2 == 0)
      vec(o, body_pos[c.body_i]);
    else
      vec(o, c.body_j >= 0 ? body_pos[c.body_j] : c.point);
  });
  o << "</Points>\n";
  cells(o, "Lines", n, 2);
  footer(o);
}

std::vector<dem::Vec3> body_contact_forces(const std::vector<dem::ContactRecord>& contacts,
                                           int n_bodies) {
  std::vector<dem::Vec3> f(n_bodies, dem::Vec3{});
  for (const dem::ContactRecord& c : contacts) {
    f[c.body_i] += c.force;
    if (c.body_j >= 0) f[c.body_j] -= c.force;
  }
  return f;
}

void PvdCollection::add(double time, const std::string& file, const std::string& name) {
  char line[512];
  std::snprintf(line, sizeof line,
                "<DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\" name=\"%s\"/>\n", time,
                file.c_str(), name.c_str());
  body_ += line;
  ++n_;
}

std::string PvdCollection::text() const {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<Collection>\n" +
         body_ + "</Collection>\n</VTKFile>\n";
}

void PvdCollection::write(const std::filesystem::path& file) const {
  write_file_atomic(file, text());
}

std::string frame_file(const std::string& kind, std::size_t frame) {
  char name[96];
  std::snprintf(name, sizeof name, "vtk/%s_%03zu.vtp", kind.c_str(), frame);
  return name;
}

}  // namespace pipelines::vtk

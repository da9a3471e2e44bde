#include "pipelines/compress/vtk_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "pipelines/common/output.hpp"

namespace pipelines {
namespace {

void put(std::ostream& o, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.7g ", v);
  o << b;
}

void header(std::ostream& o, long points, long verts, long lines, long polys) {
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
       "byte_order=\"LittleEndian\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"" << verts
    << "\" NumberOfLines=\"" << lines << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys
    << "\">\n";
}
void footer(std::ostream& o) { o << "</Piece>\n</PolyData>\n</VTKFile>\n"; }

template <class F>
void array(std::ostream& o, const char* type, const char* name, int comps, std::size_t n,
           F&& value) {
  o << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << comps
    << "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    value(k);
    if (k % 8 == 7) o << '\n';
  }
  o << "\n</DataArray>\n";
}

void vec(std::ostream& o, const dem::Vec3& v) {
  put(o, v.x);
  put(o, v.y);
  put(o, v.z);
}

/// Cells: connectivity + offsets for cells of `per` points each, numbered in order.
void cells(std::ostream& o, const char* tag, std::size_t n, int per) {
  o << "<" << tag << ">\n";
  array(o, "Int32", "connectivity", 1, n * per, [&](std::size_t k) { o << k << ' '; });
  array(o, "Int32", "offsets", 1, n, [&](std::size_t k) { o << (k + 1) * per << ' '; });
  o << "</" << tag << ">\n";
}

}  // namespace

void write_particles_vtp(std::ostream& o, const CompressionRun& run, const StateSnapshot& s) {
  const std::size_t n = s.sphere_pos.size();
  header(o, static_cast<long>(n), static_cast<long>(n), 0, 0);
  o << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  array(o, "Float64", "radius", 1, n, [&](std::size_t k) { put(o, run.sphere_radius[k]); });
  array(o, "Int32", "body_id", 1, n, [&](std::size_t k) { o << run.sphere_body[k] << ' '; });
  array(o, "Int32", "shape_class", 1, n, [&](std::size_t k) {
    o << static_cast<int>(run.particles.particles[run.sphere_body[k]].shape) << ' ';
  });
  array(o, "Float64", "velocity", 3, n,
        [&](std::size_t k) { vec(o, s.body_vel[run.sphere_body[k]]); });
  array(o, "Float64", "angular_velocity", 3, n,
        [&](std::size_t k) { vec(o, s.body_omega[run.sphere_body[k]]); });
  array(o, "Float64", "resultant_force", 3, n,
        [&](std::size_t k) { vec(o, s.body_contact_force[run.sphere_body[k]]); });
  o << "</PointData>\n<Points>\n";
  array(o, "Float64", "Points", 3, n, [&](std::size_t k) { vec(o, s.sphere_pos[k]); });
  o << "</Points>\n";
  cells(o, "Verts", n, 1);
  footer(o);
}

void write_contacts_vtp(std::ostream& o, const StateSnapshot& s, double strong_fraction) {
  std::vector<const dem::ContactRecord*> cs;
  double fmax = 0;
  for (const dem::ContactRecord& c : s.contacts) {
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
      vec(o, s.body_pos[c.body_i]);
    else
      vec(o, c.body_j >= 0 ? s.body_pos[c.body_j] : c.point);
  });
  o << "</Points>\n";
  cells(o, "Lines", n, 2);
  footer(o);
}

void write_walls_vtp(std::ostream& o, const CompressionRun& run, const StateSnapshot& s) {
  constexpr int kSeg = 48;
  const double R = run.drum_radius;
  const double top = run.walls[run.drum_wall].length;
  std::vector<dem::Vec3> pts;
  std::vector<std::vector<int>> polys;
  std::vector<int> wall_id;
  auto disk = [&](double z, int id) {
    std::vector<int> poly;
    for (int k = 0; k < kSeg; ++k) {
      const double a = 2 * std::numbers::pi * k / kSeg;
      poly.push_back(static_cast<int>(pts.size()));
      pts.push_back({R * std::cos(a), R * std::sin(a), z});
    }
    polys.push_back(poly);
    wall_id.push_back(id);
  };
  disk(0.0, run.floor_wall);
  disk(s.platen_z, run.platen_wall);
  const int base = static_cast<int>(pts.size());
  for (int k = 0; k < kSeg; ++k) {
    const double a = 2 * std::numbers::pi * k / kSeg;
    pts.push_back({R * std::cos(a), R * std::sin(a), 0.0});
    pts.push_back({R * std::cos(a), R * std::sin(a), top});
  }
  for (int k = 0; k < kSeg; ++k) {
    const int k1 = (k + 1) % kSeg;
    polys.push_back({base + 2 * k, base + 2 * k1, base + 2 * k1 + 1, base + 2 * k + 1});
    wall_id.push_back(run.drum_wall);
  }
  header(o, static_cast<long>(pts.size()), 0, 0, static_cast<long>(polys.size()));
  o << "<CellData Scalars=\"wall\">\n";
  array(o, "Int32", "wall", 1, wall_id.size(), [&](std::size_t k) { o << wall_id[k] << ' '; });
  o << "</CellData>\n<Points>\n";
  array(o, "Float64", "Points", 3, pts.size(), [&](std::size_t k) { vec(o, pts[k]); });
  o << "</Points>\n<Polys>\n";
  std::size_t total = 0;
  o << "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& p : polys)
    for (int v : p) o << v << ' ';
  o << "\n</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (const auto& p : polys) o << (total += p.size()) << ' ';
  o << "\n</DataArray>\n</Polys>\n";
  footer(o);
}

std::vector<std::string> write_vtk_series(const CompressionRun& run,
                                          const std::vector<std::size_t>& idx,
                                          const std::vector<std::string>& names,
                                          double strong_fraction, bool contacts,
                                          const std::filesystem::path& out) {
  std::filesystem::create_directories(out / "vtk");
  std::vector<std::size_t> frames;
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    auto it = std::find(frames.begin(), frames.end(), idx[k]);
    if (it == frames.end()) {
      frames.push_back(idx[k]);
      labels.push_back(names[k]);
    } else {
      labels[it - frames.begin()] += "," + names[k];
    }
  }
  std::vector<std::string> kinds{"particles", "walls"};
  if (contacts) kinds.push_back("contacts");
  for (const std::string& kind : kinds) {
    std::string pvd =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n<Collection>\n";
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const StateSnapshot& s = run.snapshots[frames[f]];
      char name[64];
      std::snprintf(name, sizeof name, "vtk/%s_%03zu.vtp", kind.c_str(), f);
      AtomicFile file(out / name);
      if (kind == "particles") write_particles_vtp(file.stream(), run, s);
      if (kind == "walls") write_walls_vtp(file.stream(), run, s);
      if (kind == "contacts") write_contacts_vtp(file.stream(), s, strong_fraction);
      file.commit();
      char line[256];
      std::snprintf(line, sizeof line,
                    "<DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\" name=\"%s\"/>\n", s.time,
                    name, labels[f].c_str());
      pvd += line;
    }
    pvd += "</Collection>\n</VTKFile>\n";
    write_file_atomic(out / (kind + ".pvd"), pvd);
  }
  std::vector<std::string> out_names;
  for (const std::string& k : kinds) out_names.push_back(k + ".pvd");
  return out_names;
}

}  // namespace pipelines

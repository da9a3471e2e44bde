#include "pipelines/compress/vtk_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "pipelines/common/output.hpp"
#include "pipelines/common/vtk_polydata.hpp"

namespace pipelines {

using vtk::array;
using vtk::footer;
using vtk::header;
using vtk::vec;

void write_particles_vtp(std::ostream& o, const CompressionRun& run, const StateSnapshot& s) {
  std::vector<int> shape(run.particles.particles.size());
  for (std::size_t b = 0; b < shape.size(); ++b)
    shape[b] = static_cast<int>(run.particles.particles[b].shape);
  vtk::SphereFrame f;
  f.sphere_pos = &s.sphere_pos;
  f.sphere_radius = &run.sphere_radius;
  f.sphere_body = &run.sphere_body;
  f.body_shape_class = &shape;
  f.body_vel = &s.body_vel;
  f.body_omega = &s.body_omega;
  f.body_force = &s.body_contact_force;
  vtk::write_spheres_vtp(o, f);
}

void write_contacts_vtp(std::ostream& o, const StateSnapshot& s, double strong_fraction) {
  vtk::write_contacts_vtp(o, s.contacts, s.body_pos, strong_fraction);
}

void write_walls_vtp(std::ostream& o, const CompressionRun& run, const StateSnapshot& s) {
  constexpr int kSeg = 48;
  const double R = run.drum_radius;
  const double top = run.walls[run.drum_wall].length;
  std::vector<dem::Vec3> pts;
  std::vector<std::vector<int>> polys;
  std::vector<int> wall_id;
  auto disk = [&](double z, int id) {
    const double r = run.walls[id].radius > 0 ? run.walls[id].radius : R;
    std::vector<int> poly;
    for (int k = 0; k < kSeg; ++k) {
      const double a = 2 * std::numbers::pi * k / kSeg;
      poly.push_back(static_cast<int>(pts.size()));
      pts.push_back({r * std::cos(a), r * std::sin(a), z});
    }
    polys.push_back(poly);
    wall_id.push_back(id);
  };
  disk(0.0, run.floor_wall);
  disk(s.platen_z, run.platen_wall);
  // The side of a cylinder of radius r from z0 to z1, as kSeg quads.
  auto tube = [&](double r, double z0, double z1, int id) {
    const int base = static_cast<int>(pts.size());
    for (int k = 0; k < kSeg; ++k) {
      const double a = 2 * std::numbers::pi * k / kSeg;
      pts.push_back({r * std::cos(a), r * std::sin(a), z0});
      pts.push_back({r * std::cos(a), r * std::sin(a), z1});
    }
    for (int k = 0; k < kSeg; ++k) {
      const int k1 = (k + 1) % kSeg;
      polys.push_back({base + 2 * k, base + 2 * k1, base + 2 * k1 + 1, base + 2 * k + 1});
      wall_id.push_back(id);
    }
  };
  tube(R, 0.0, top, run.drum_wall);
  // An indenter's rod, up to the top of the drum (a full platen's side is the drum's).
  const dem::Wall& platen = run.walls[run.platen_wall];
  if (platen.radius > 0 && platen.radius < R && platen.thickness > 0 && s.platen_z < top)
    tube(platen.radius, s.platen_z, std::min(top, s.platen_z + platen.thickness), run.platen_wall);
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

namespace {

/// Writes vtk/<prefix><kind>_NNN.vtp of states[frames[f]] and <prefix><kind>.pvd for each kind.
void write_series(const CompressionRun& run, const std::vector<StateSnapshot>& states,
                  const std::vector<std::size_t>& frames, const std::vector<std::string>& labels,
                  const std::vector<std::string>& kinds, const std::string& prefix,
                  double strong_fraction, const std::filesystem::path& out) {
  std::filesystem::create_directories(out / "vtk");
  for (const std::string& kind : kinds) {
    vtk::PvdCollection pvd;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const StateSnapshot& s = states[frames[f]];
      const std::string name = vtk::frame_file(prefix + kind, f);
      AtomicFile file(out / name);
      if (kind == "particles") write_particles_vtp(file.stream(), run, s);
      if (kind == "walls") write_walls_vtp(file.stream(), run, s);
      if (kind == "contacts") write_contacts_vtp(file.stream(), s, strong_fraction);
      file.commit();
      pvd.add(s.time, name, labels[f]);
    }
    pvd.write(out / (prefix + kind + ".pvd"));
  }
}

}  // namespace

std::vector<std::string> write_vtk_series(const CompressionRun& run,
                                          const std::vector<std::size_t>& idx,
                                          const std::vector<std::string>& names,
                                          double strong_fraction, bool contacts,
                                          const std::filesystem::path& out) {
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
  write_series(run, run.snapshots, frames, labels, kinds, "", strong_fraction, out);
  std::vector<std::string> out_names;
  for (const std::string& k : kinds) out_names.push_back(k + ".pvd");
  return out_names;
}

std::vector<std::string> write_vtk_animation(const CompressionRun& run,
                                             const std::filesystem::path& out) {
  if (run.animation.empty()) return {};
  std::vector<std::size_t> frames(run.animation.size());
  std::vector<std::string> labels;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    frames[f] = f;
    labels.push_back(run.animation[f].label);
  }
  write_series(run, run.animation, frames, labels, {"particles", "walls"}, "animation_", 0, out);
  return {"animation_particles.pvd", "animation_walls.pvd"};
}

}  // namespace pipelines

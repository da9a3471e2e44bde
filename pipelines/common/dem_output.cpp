#include "pipelines/common/dem_output.hpp"

#include <cstdio>

#include "pipelines/common/csv.hpp"
#include "pipelines/common/output.hpp"

namespace pipelines {

void write_bodies_header(std::ostream& out) {
  out << "time_s,body,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,qw,qx,qy,qz\n";
}

void write_bodies_rows(std::ostream& out, const dem::System& sys) {
  for (int b = 0; b < sys.n_bodies(); ++b) {
    const dem::Quat& q = sys.body_orientation()[b];
    csv_row(out, sys.time(), b, sys.body_position()[b], sys.body_velocity()[b],
            sys.body_angular_velocity()[b], q.w, q.x, q.y, q.z);
  }
}

void write_contacts_header(std::ostream& out) {
  out << "time_s,body_i,body_j,wall,overlap_m,fn_N,ft_N,fx_N,fy_N,fz_N,px_m,py_m,pz_m\n";
}

void write_contacts_rows(std::ostream& out, const dem::System& sys) {
  for (const dem::ContactRecord& c : sys.contacts())
    csv_row(out, sys.time(), c.body_i, c.body_j,
            c.wall >= 0 ? std::string_view(sys.walls()[c.wall].name) : std::string_view(),
            c.overlap, c.normal_force, c.tangential_force, c.force, c.point);
}

void write_walls_header(std::ostream& out) { out << "time_s,wall,x_m,y_m,z_m,fx_N,fy_N,fz_N\n"; }

void write_walls_rows(std::ostream& out, const dem::System& sys) {
  for (int w = 0; w < sys.n_walls(); ++w)
    csv_row(out, sys.time(), std::string_view(sys.walls()[w].name), sys.walls()[w].point,
            sys.wall_force(w));
}

DemVtkSeries::DemVtkSeries(std::filesystem::path out, bool contacts)
    : out_(std::move(out)), contacts_(contacts) {
  std::filesystem::create_directories(out_ / "vtk");
}

void DemVtkSeries::write_frame(const dem::System& sys) {
  const std::size_t f = particles_.size();
  char label[64];
  std::snprintf(label, sizeof label, "t = %.6g s", sys.time());
  const std::vector<dem::ContactRecord> cs = sys.contacts();
  const std::vector<dem::Vec3> force = vtk::body_contact_forces(cs, sys.n_bodies());
  vtk::SphereFrame frame;
  frame.sphere_pos = &sys.sphere_position();
  frame.sphere_radius = &sys.sphere_radius();
  frame.sphere_body = &sys.sphere_body();
  frame.body_vel = &sys.body_velocity();
  frame.body_omega = &sys.body_angular_velocity();
  frame.body_force = &force;
  const std::string pname = vtk::frame_file("particles", f);
  AtomicFile p(out_ / pname);
  vtk::write_spheres_vtp(p.stream(), frame);
  p.commit();
  particles_.add(sys.time(), pname, label);
  particles_.write(out_ / "particles.pvd");
  if (!contacts_) return;
  // gangue dem has no strong-chain threshold of its own: the analysis default, 1/3.
  const std::string cname = vtk::frame_file("contacts", f);
  AtomicFile c(out_ / cname);
  vtk::write_contacts_vtp(c.stream(), cs, sys.body_position(), 1.0 / 3.0);
  c.commit();
  contact_lines_.add(sys.time(), cname, label);
  contact_lines_.write(out_ / "contacts.pvd");
}

std::vector<std::string> DemVtkSeries::files() const {
  std::vector<std::string> f{"particles.pvd"};
  if (contacts_) f.push_back("contacts.pvd");
  return f;
}

}  // namespace pipelines

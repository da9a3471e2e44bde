#include "pipelines/dem_output.hpp"

#include <cstdio>

namespace pipelines {
namespace {
// Full double precision so a CSV can be compared exactly between runs.
void put(std::ostream& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  out << buf;
}
void put3(std::ostream& out, const dem::Vec3& v) {
  put(out, v.x);
  out << ',';
  put(out, v.y);
  out << ',';
  put(out, v.z);
}
}  // namespace

void write_bodies_header(std::ostream& out) {
  out << "time_s,body,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,qw,qx,qy,qz\n";
}

void write_bodies_rows(std::ostream& out, const dem::System& sys) {
  for (int b = 0; b < sys.n_bodies(); ++b) {
    put(out, sys.time());
    out << ',' << b << ',';
    put3(out, sys.body_position()[b]);
    out << ',';
    put3(out, sys.body_velocity()[b]);
    out << ',';
    put3(out, sys.body_angular_velocity()[b]);
    const dem::Quat& q = sys.body_orientation()[b];
    out << ',';
    put(out, q.w);
    out << ',';
    put3(out, {q.x, q.y, q.z});
    out << '\n';
  }
}

void write_contacts_header(std::ostream& out) {
  out << "time_s,body_i,body_j,wall,overlap_m,fn_N,ft_N,fx_N,fy_N,fz_N,px_m,py_m,pz_m\n";
}

void write_contacts_rows(std::ostream& out, const dem::System& sys) {
  for (const dem::ContactRecord& c : sys.contacts()) {
    put(out, sys.time());
    out << ',' << c.body_i << ',' << c.body_j << ','
        << (c.wall >= 0 ? sys.walls()[c.wall].name : std::string()) << ',';
    put(out, c.overlap);
    out << ',';
    put(out, c.normal_force);
    out << ',';
    put(out, c.tangential_force);
    out << ',';
    put3(out, c.force);
    out << ',';
    put3(out, c.point);
    out << '\n';
  }
}

void write_walls_header(std::ostream& out) {
  out << "time_s,wall,x_m,y_m,z_m,fx_N,fy_N,fz_N\n";
}

void write_walls_rows(std::ostream& out, const dem::System& sys) {
  for (int w = 0; w < sys.n_walls(); ++w) {
    put(out, sys.time());
    out << ',' << sys.walls()[w].name << ',';
    put3(out, sys.walls()[w].point);
    out << ',';
    put3(out, sys.wall_force(w));
    out << '\n';
  }
}

}  // namespace pipelines

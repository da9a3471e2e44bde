#include "pipelines/common/dem_output.hpp"

#include "pipelines/common/csv.hpp"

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

}  // namespace pipelines

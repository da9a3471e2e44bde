#pragma once
/// \file ParaView-readable VTK XML PolyData (ASCII) pieces shared by every simulation that
/// writes a time series: spheres as points (radius, body id, velocities, optional per-body
/// fields), contacts as lines with their force, and the .pvd collection that lists frames.
/// `gangue compress` (compress/vtk_output) and `gangue dem` (cli/dem) both write through it.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "dem/system.hpp"

namespace pipelines::vtk {

/// One number as "%.7g " (the precision every gangue .vtp uses).
inline void put(std::ostream& o, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.7g ", v);
  o << b;
}
inline void vec(std::ostream& o, const dem::Vec3& v) {
  put(o, v.x);
  put(o, v.y);
  put(o, v.z);
}
/// <VTKFile> ... <Piece> opening with the declared counts.
void header(std::ostream& o, long points, long verts, long lines, long polys);
void footer(std::ostream& o);
/// One ASCII DataArray of n tuples; value(k) writes tuple k.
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
/// Cells: connectivity + offsets for n cells of `per` points each, numbered in order.
void cells(std::ostream& o, const char* tag, std::size_t n, int per);

/// The spheres of one frame. Per-sphere arrays are indexed by sphere, per-body by body
/// (sphere_body maps one to the other). Optional fields left empty are not written.
struct SphereFrame {
  const std::vector<dem::Vec3>* sphere_pos = nullptr;  ///< centres [m]
  const std::vector<double>* sphere_radius = nullptr;  ///< [m]
  const std::vector<int32_t>* sphere_body = nullptr;   ///< owning body of each sphere
  const std::vector<int>* body_shape_class = nullptr;  ///< optional
  const std::vector<dem::Vec3>* body_vel = nullptr;    ///< [m/s]
  const std::vector<dem::Vec3>* body_omega = nullptr;  ///< [rad/s]
  const std::vector<dem::Vec3>* body_force = nullptr;  ///< optional: resultant contact force [N]
};
/// Point data radius, body_id, [shape_class], velocity, angular_velocity, [resultant_force];
/// one vertex per sphere.
void write_spheres_vtp(std::ostream& o, const SphereFrame& f);

/// Contacts carrying load (normal force > 0) as lines from body_i's centre to body_j's, or
/// to the wall contact point; cell data force_N, normal_force_N, force, strong (a pair whose
/// force exceeds strong_fraction x the largest pair force), wall (-1 for a pair).
void write_contacts_vtp(std::ostream& o, const std::vector<dem::ContactRecord>& contacts,
                        const std::vector<dem::Vec3>& body_pos, double strong_fraction);

/// Resultant contact force on each body from a contact list [N].
std::vector<dem::Vec3> body_contact_forces(const std::vector<dem::ContactRecord>& contacts,
                                           int n_bodies);

/// A .pvd collection: one DataSet per frame (time [s], file relative to the .pvd, name).
class PvdCollection {
 public:
  void add(double time, const std::string& file, const std::string& name);
  std::size_t size() const { return n_; }
  std::string text() const;
  /// Writes text() atomically to `file`.
  void write(const std::filesystem::path& file) const;

 private:
  std::string body_;
  std::size_t n_ = 0;
};

/// "vtk/<kind>_NNN.vtp" (three digits at least).
std::string frame_file(const std::string& kind, std::size_t frame);

}  // namespace pipelines::vtk

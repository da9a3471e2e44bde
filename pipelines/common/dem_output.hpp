#pragma once
/// \file Time-history writers for a DEM run: body states, contacts and wall forces as CSV.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/common/vtk_polydata.hpp"

namespace pipelines {

/// Header and rows of bodies.csv: time, body, position [m], velocity [m/s], angular
/// velocity [rad/s], orientation quaternion.
void write_bodies_header(std::ostream& out);
void write_bodies_rows(std::ostream& out, const dem::System& sys);
/// Header and rows of contacts.csv: time, bodies (or wall), overlap [m], normal and
/// tangential force magnitude [N], force vector on body_i [N], contact point [m].
void write_contacts_header(std::ostream& out);
void write_contacts_rows(std::ostream& out, const dem::System& sys);
/// Header and rows of walls.csv: time, wall, position [m], force of the particles on it [N].
void write_walls_header(std::ostream& out);
void write_walls_rows(std::ostream& out, const dem::System& sys);

/// The VTK series of a DEM run, written frame by frame as it goes: vtk/particles_NNN.vtp
/// (spheres: radius, body id, velocity, angular velocity, resultant contact force of the
/// body) and, with `contacts`, vtk/contacts_NNN.vtp (the same lines and cell data as
/// `gangue compress`), listed in particles.pvd and contacts.pvd (rewritten after each frame,
/// so a run stopped early leaves a readable series).
class DemVtkSeries {
 public:
  DemVtkSeries(std::filesystem::path out, bool contacts);
  /// Writes the frame of the system's current state, named "t = <time> s".
  void write_frame(const dem::System& sys);
  /// The .pvd names, relative to `out`.
  std::vector<std::string> files() const;
  std::size_t frames() const { return particles_.size(); }

 private:
  std::filesystem::path out_;
  bool contacts_;
  vtk::PvdCollection particles_, contact_lines_;
};

}  // namespace pipelines

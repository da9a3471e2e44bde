#pragma once
/// \file ParaView-readable VTK XML PolyData (ASCII) time series of a compression run:
/// particles (spheres: radius, body id, velocity, angular velocity, resultant contact force
/// of the body), contacts (lines between body centres, or to the wall contact point, with
/// the force) and walls (floor, drum, platen), each a .pvd collection over the states.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "pipelines/compress/run_records.hpp"

namespace pipelines {

/// Writes vtk/{particles,contacts,walls}_NNN.vtp and particles.pvd, contacts.pvd, walls.pvd
/// into `out` for the given snapshots (duplicates skipped); returns the .pvd names.
std::vector<std::string> write_vtk_series(const CompressionRun& run,
                                          const std::vector<std::size_t>& state_index,
                                          const std::vector<std::string>& state_name,
                                          double strong_fraction, bool contacts,
                                          const std::filesystem::path& out);

/// The loading animation (run.animation, output.vtk_animation_strain): particles and walls
/// as vtk/animation_{particles,walls}_NNN.vtp, listed in animation_particles.pvd and
/// animation_walls.pvd; returns the .pvd names (none for a run without frames).
std::vector<std::string> write_vtk_animation(const CompressionRun& run,
                                             const std::filesystem::path& out);

/// One particles .vtp of snapshot s.
void write_particles_vtp(std::ostream& o, const CompressionRun& run, const StateSnapshot& s);
/// One contacts .vtp of snapshot s (strong: force > strong_fraction x max pair force).
void write_contacts_vtp(std::ostream& o, const StateSnapshot& s, double strong_fraction);
/// The walls at snapshot s: floor and platen disks, the drum as quads.
void write_walls_vtp(std::ostream& o, const CompressionRun& run, const StateSnapshot& s);

}  // namespace pipelines

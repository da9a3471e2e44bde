#pragma once
/// \file State files of `gangue dem` (docs/scenario.md, `[start]`): the final state of a run
/// with its contact history, so that a later scenario continues it as if it had never
/// stopped. A framed binary file (binary_file.hpp, magic "GANGUEST"): the body, sphere and
/// wall counts, the time step and the sphere radii, then dem::System::RawState (poses, velocities,
/// angular momenta, forces and torques, wall points and velocities, pair and wall tangential
/// springs, time, step).
///
/// What is not stored is rebuilt: the bodies, templates, materials and walls come from the
/// scenario, then the saved state is put over them (dem::System::restore).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/system.hpp"

namespace pipelines {

/// A state file's contents.
struct DemStateFile {
  std::uint64_t n_bodies = 0, n_spheres = 0, n_walls = 0;
  double dt = 0;  ///< time step of the run that wrote it [s]
  /// Sphere radii [m], by sphere index: the bodies the state belongs to (a fill of another
  /// seed has the same counts but not the same spheres).
  std::vector<double> sphere_radius;
  dem::System::RawState state{};
};

/// Writes the state of `sys` atomically. \throws std::runtime_error naming the file.
void write_dem_state(const std::filesystem::path& file, const dem::System& sys);

/// \throws std::runtime_error naming the file: missing, not a gangue dem state file, another
/// format version or build, truncated or corrupt (checksum, array lengths against the counts).
DemStateFile read_dem_state(const std::filesystem::path& file);

/// Puts the state of `file` over `sys` (built from its scenario and initialised). Walls keep
/// their saved positions; a servo wall its saved speed, every other wall the velocity its
/// scenario gives (or its program's). Returns warnings (a different time step).
/// \throws std::runtime_error as read_dem_state, and std::invalid_argument naming the file
/// when its body, sphere or wall counts or its sphere radii differ from the system's.
std::vector<std::string> restore_dem_state(dem::System& sys, const std::filesystem::path& file);

}  // namespace pipelines

#pragma once
/// \file DEM scenario files (TOML) -> a validated description -> a dem::System.
/// Every key is documented in docs/scenario.md.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/common/config.hpp"

namespace pipelines {

/// Reads `[materials.NAME]` tables and `[[interactions]]` into a table.
/// \throws ConfigError naming the key and value.
dem::MaterialTable read_materials(const Config& cfg);
/// Reads the `[walls.NAME]` tables (materials must be known).
std::vector<dem::Wall> read_walls(const Config& cfg, const dem::MaterialTable& materials);
/// Reads a `[simulation]`-style table of run settings at `prefix`.
dem::Settings read_settings(const Config& cfg, const std::string& prefix);

struct SphereSpec {
  double radius = 0;  ///< [m]
  int material = 0;
  dem::BodyState state;
  bool fixed = false;  ///< a fixed particle (never moves, has contacts)
};
struct ClumpSpec {
  int tmpl = 0;
  int material = 0;
  dem::BodyState state;
  bool fixed = false;
};

/// Everything a `gangue dem` run needs, validated.
struct DemScenario {
  dem::Settings settings;
  dem::MaterialTable materials;
  std::vector<dem::Wall> walls;
  std::vector<dem::BodyTemplate> templates;
  std::vector<SphereSpec> spheres;
  std::vector<ClumpSpec> clumps;
  double duration = 0;         ///< [s]
  double output_interval = 0;  ///< [s]
  bool write_contacts = true;
  /// VTK series ([output]): frames every vtk_interval [s] when `vtk`; contacts as lines.
  bool vtk = true;
  double vtk_interval = 0;  ///< [s]
  bool vtk_contacts = true;
  /// `[start] state`: a state file (dem_state.hpp) the run continues from; empty = none.
  std::filesystem::path start_state;
};

/// Reads and validates a scenario; random fills use `seed`. Refuses unknown keys.
DemScenario read_dem_scenario(const Config& cfg, std::uint64_t seed);
/// Builds and initialises the system.
dem::System build_system(const DemScenario& s);

/// Random sequential placement of non-overlapping spheres inside a vertical cylinder.
/// \throws std::runtime_error if the spheres do not fit after many attempts.
std::vector<dem::Vec3> place_spheres_in_cylinder(const std::vector<double>& radii,
                                                 dem::Vec3 axis_base, double cylinder_radius,
                                                 double z_min, double z_max, std::uint64_t seed);

}  // namespace pipelines

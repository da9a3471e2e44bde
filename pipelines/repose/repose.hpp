#pragma once
/// \file The angle-of-repose test by a lifted cylinder (docs/repose.md): the sample of gangue
/// compress is filled into a cylinder standing on a rough plate (a layer of fixed spheres on
/// the floor plane) and deposited under gravity; the cylinder is lifted at a constant speed
/// until its lower edge is above every particle; the heap comes to rest; its angle is fitted
/// on the surface profiles of heap_profile.hpp.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/compress/particle_factory.hpp"
#include "pipelines/repose/heap_profile.hpp"
#include "pipelines/repose/repose_spec.hpp"

namespace pipelines {

/// The measured heap: profiles, fits per sector and their statistics.
struct HeapAngle {
  double z_base = 0;             ///< the plate top (the heap's base) [m]
  double height = 0;             ///< highest sphere top above the base [m]
  double bin_width = 0;          ///< [m]
  double z_low = 0, z_high = 0;  ///< the fitted band of heights [m]
  std::vector<SectorProfile> profiles;
  std::vector<std::optional<FlankFit>> fits;  ///< per sector; empty: too few points
  std::vector<std::optional<double>> foot;    ///< per sector: where its line meets the base [m]
  MeanStd angle_deg;                          ///< over the sectors with a fit [deg]
  MeanStd radius;                             ///< foot radius over the sectors [m]
  double outermost = 0;  ///< radial distance of the farthest particle's centre [m]
};

/// Measures a heap (spheres of the particles only, not the plate's). Pure.
HeapAngle measure_heap(const std::vector<dem::Vec3>& centres, const std::vector<double>& radii,
                       double z_base, const AngleSpec& spec, double bin_width);

/// Everything a repose run produces.
struct ReposeRun {
  ParticleSet particles;
  int n_plate_spheres = 0;
  double plate_sphere_diameter = 0, plate_diameter = 0;  ///< [m]
  double dt = 0, rayleigh_time = 0;                      ///< [s]
  // Phases: simulated times [s] at their ends, wall-clock seconds spent in each.
  double fill_end = 0, lift_end = 0, rest_end = 0;
  double fill_wall_seconds = 0, lift_wall_seconds = 0, rest_wall_seconds = 0;
  long steps = 0;
  double fill_top = 0;     ///< highest sphere top after the filling [m]
  double fill_height = 0;  ///< mean bed height in the cylinder after the filling [m]
  double rms_speed = 0;    ///< at rest [m/s]
  /// The final state, particles' spheres and bodies only (plate excluded).
  std::vector<dem::Vec3> sphere_pos, body_pos, body_vel, body_omega;
  std::vector<dem::Vec3> body_contact_force;  ///< resultant contact force per particle [N]
  std::vector<double> sphere_radius;
  std::vector<int32_t> sphere_body;
  HeapAngle heap;
  std::vector<std::string> warnings;
};

/// Runs the test. \throws std::runtime_error (placement impossible, the filling or the heap
/// never at rest within its max_time), dem::SimulationError (numerical failure).
ReposeRun run_repose(const ReposeSpec& spec, std::uint64_t seed,
                     const std::function<void(const std::string&)>& progress = {});

/// The plate's sphere centres: a hexagonal layer of touching spheres of `diameter` (spaced by
/// 1.001 x diameter, so that no two overlap) resting on z = 0, inside the disc of
/// `plate_diameter` about the z axis [m].
std::vector<dem::Vec3> plate_centres(double diameter, double plate_diameter);

}  // namespace pipelines

#pragma once
/// \file The `gangue repose` configuration: the sample of gangue compress (SampleSpec, its
/// keys and reader) in a cylinder standing on a rough plate, the lift, the rest criterion and
/// the angle measurement. Every key is documented in docs/repose.md.

#include "pipelines/common/config.hpp"
#include "pipelines/compress/sample_spec.hpp"

namespace pipelines {

/// The lifted cylinder.
struct CylinderSpec {
  double diameter = 0.060;              ///< inner diameter [m], > 0
  double height = 0.100;                ///< [m], > 0
  double lift_speed = 0.05;             ///< upward speed of the lift [m/s], > 0
  std::string material_name = "steel";  ///< cylinder.material
  int material = 0;
};

/// The rough plate: a hexagonal layer of fixed spheres on the floor plane.
struct PlateSpec {
  /// Diameter of the plate's spheres [m]; 0 = the smallest sphere diameter of the sample (so
  /// the plate never sets the time step).
  double sphere_diameter = 0;
  /// Diameter of the disc they cover [m]; 0 = 3 x the cylinder diameter.
  double diameter = 0;
  std::string material_name;  ///< plate.material (also the floor plane); "" = sample.material
  int material = 0;
};

/// The heap coming to rest after the lift.
struct RestSpec {
  double settle_speed = 0.005;   ///< rest when the rms speed falls below [m/s], > 0
  double check_interval = 1e-3;  ///< simulated time between kinetic-energy checks [s], > 0
  double min_time = 0.05;        ///< never at rest sooner after the cylinder is clear [s], >= 0
  double max_time = 3.0;         ///< give up (error) this long after the lift started [s], > 0
};

/// The angle measurement (heap_profile.hpp).
struct AngleSpec {
  int sectors = 8;         ///< azimuthal sectors, even, 2..72
  double bin_width = 0;    ///< radial bin [m]; 0 = half the mean sieve size of the sample
  double flank_low = 0.2;  ///< the flank: heights above the base in [low, high] x the heap height
  double flank_high = 0.8;
};

struct ReposeOutputSpec {
  bool plots = true;
  bool vtk = true;
};

struct ReposeSpec : SampleSpec {
  CylinderSpec cylinder;
  PlateSpec plate;
  DepositionSpec deposition;  ///< the filling of the cylinder (deposition.*, as compress)
  RestSpec rest;
  AngleSpec angle;
  ReposeOutputSpec output;
};

/// Checks every rule of docs/repose.md. \throws SpecError naming the key.
void validate(const ReposeSpec& s);

/// Reads the whole configuration, validates it and refuses unknown keys.
/// \throws ConfigError naming the file, key and value.
ReposeSpec read_repose_spec(const Config& cfg);

}  // namespace pipelines

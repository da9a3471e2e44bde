#pragma once
/// \file Per-sphere data of a run, structure of arrays, indexed by sphere index. The spheres
/// of one body are contiguous (BodyArrays::first_sphere, n_spheres).

#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

/// Spheres, one contiguous array per field. Positions are derived from the body pose every
/// step (integrate.hpp); everything else is fixed after System::initialize().
struct SphereArrays {
  std::vector<Vec3> position;     ///< centre, world frame [m]
  std::vector<Vec3> offset;       ///< centre in the body's principal frame [m]
  std::vector<double> radius;     ///< [m]
  std::vector<int32_t> body;      ///< owning body index
  std::vector<int32_t> material;  ///< index into the MaterialTable
  /// 1: the sphere is a whole body, so its levers lie along the contact normal (a cheaper
  /// kernel path with the same result).
  std::vector<uint8_t> single;

  int size() const { return static_cast<int>(position.size()); }
};

}  // namespace dem

#pragma once
/// \file Velocity-Verlet (central difference) integration of rigid bodies: the half kicks, the
/// drift, the rotation of clumps, the placement of their spheres and the drift of walls.
///
/// A step is kick_drift() (half kick with the last forces, drift, rotation, sphere
/// placement), then new forces, then half_kick(). Plain spheres rotate with their scalar
/// inertia; clumps carry their world angular momentum and rotate by the implicit midpoint
/// rule. Each body is advanced on its own, so the thread count never changes a result.

#include <vector>

#include "dem/body_arrays.hpp"
#include "dem/sphere_arrays.hpp"
#include "dem/vec3.hpp"
#include "dem/walls.hpp"

namespace dem {

/// Half kick with bodies.force/torque, drift by dt [s], rotation and sphere placement, in
/// one pass over the bodies (fixed bodies are skipped). Returns the largest squared displacement
/// [m^2] of a sphere from `reference` (positions at the last neighbour build; empty: 0).
/// close_last_step: first make the last step's second half kick (half_kick()) in the same
/// pass, bitwise as the two passes would; one pass over the bodies' arrays instead of two.
double kick_drift(BodyArrays& bodies, SphereArrays& spheres, double dt,
                  const std::vector<Vec3>& reference, bool close_last_step = false);
/// Second half kick with bodies.force/torque: v += dt/2 F/m, omega (or L) += dt/2 tau.
void half_kick(BodyArrays& bodies, double dt);
/// Places every sphere at its body's pose; returns the largest squared displacement [m^2]
/// from `reference` (empty: 0).
double place_spheres(const BodyArrays& bodies, SphereArrays& spheres,
                     const std::vector<Vec3>& reference);
/// Translates every wall by dt [s] times its prescribed velocity.
void drift_walls(std::vector<Wall>& walls, double dt);

}  // namespace dem

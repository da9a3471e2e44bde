#include "dem/integrate.hpp"

#include <algorithm>
#include <cstdint>

#include "dem/clump_rotation.hpp"
#include "dem/parallel.hpp"

namespace dem {
namespace {

/// Sphere centres of body b follow its pose; returns the largest squared displacement of
/// its spheres from `reference` (0 when reference is empty).
double place_body_spheres(const BodyArrays& bodies, SphereArrays& spheres,
                          const std::vector<Vec3>& reference, int b) {
  const int first = bodies.first_sphere[b];
  const bool tracked = !reference.empty();
  double max_d2 = 0.0;
  if (bodies.template_index[b] < 0) {
    spheres.position[first] = bodies.position[b];
    if (tracked) max_d2 = norm2(spheres.position[first] - reference[first]);
    return max_d2;
  }
  const RotationMatrix r(bodies.orientation[b]);
  for (int s = first; s < first + bodies.n_spheres[b]; ++s) {
    spheres.position[s] = bodies.position[b] + r * spheres.offset[s];
    if (tracked) max_d2 = std::max(max_d2, norm2(spheres.position[s] - reference[s]));
  }
  return max_d2;
}

}  // namespace

double kick_drift(BodyArrays& bodies, SphereArrays& spheres, double dt,
                  const std::vector<Vec3>& reference, bool close_last_step) {
  const double h = 0.5 * dt;
  const int nb = bodies.size();
  // Raw pointers: writes through a Vec3& could alias a vector's own pointer as far as the
  // compiler knows, which made it reload every array's address for every body.
  Vec3* const pos = bodies.position.data();
  Vec3* const vel = bodies.velocity.data();
  Vec3* const omega = bodies.angular_velocity.data();
  Vec3* const angmom = bodies.angular_momentum.data();
  const Vec3* const force = bodies.force.data();
  const Vec3* const torque = bodies.torque.data();
  const double* const inv_mass = bodies.inv_mass.data();
  const Vec3* const inv_inertia = bodies.inv_inertia.data();
  const std::int32_t* const tmpl = bodies.template_index.data();
  const std::int32_t* const first = bodies.first_sphere.data();
  const std::uint8_t* const fixed = bodies.fixed.data();
  Vec3* const sphere_pos = spheres.position.data();
  const Vec3* const ref = reference.empty() ? nullptr : reference.data();
  // Blocks of bodies at fixed boundaries (never the thread's share), so a body's rotation
  // batch, and with it its result, is the same whatever the thread count.
  const int n_blocks = (nb + kRotationBatchCapacity - 1) / kRotationBatchCapacity;
  double max_d2 = 0.0;
#pragma omp parallel reduction(max : max_d2) if (nb >= kParallelMin)
  {
    RotationBatch batch;  // per thread (~30 kB)
#pragma omp for schedule(static)
    for (int k = 0; k < n_blocks; ++k) {
      const int b0 = k * kRotationBatchCapacity, b1 = std::min(nb, b0 + kRotationBatchCapacity);
      batch.n = 0;
      for (int b = b0; b < b1; ++b) {
        if (fixed[b]) continue;  // never moves: its spheres stay where they were built
        // The last step's second half kick first, as half_kick() makes it (the same
        // operations in the same order, so the result is bitwise that of the two passes).
        const double hm = h * inv_mass[b];
        if (close_last_step) vel[b] += hm * force[b];
        vel[b] += hm * force[b];
        pos[b] += dt * vel[b];
        if (tmpl[b] < 0) {
          const double hi = h * inv_inertia[b].x;
          if (close_last_step) omega[b] += hi * torque[b];
          omega[b] += hi * torque[b];
        } else {
          // Rigid rotation with the full inertia: the world angular momentum takes the
          // torque half-kick; the orientation advances by the implicit midpoint rule
          // (clump_rotation.hpp), a batch of the block's clumps at a time. (half_kick()'s
          // angular velocity is not needed: the rotation sets it.)
          if (close_last_step) angmom[b] += h * torque[b];
          angmom[b] += h * torque[b];
          batch.push(b, angmom[b], inv_inertia[b], bodies.orientation[b]);
        }
      }
      // The spheres follow in a pass of their own: fewer streams at a time for the prefetcher
      // (one pass for both took twice as long on B1).
      double block_d2 = 0.0;
      for (int b = b0; b < b1; ++b) {
        if (fixed[b] || tmpl[b] >= 0) continue;
        const int s = first[b];
        sphere_pos[s] = pos[b];
        if (ref) block_d2 = std::max(block_d2, norm2(sphere_pos[s] - ref[s]));
      }
      max_d2 = std::max(max_d2, block_d2);
      if (batch.n == 0) continue;
      rotate_clump_batch(batch, dt);
      for (int i = 0; i < batch.n; ++i) {
        const int b = batch.body[i];
        if (batch.large[i] != 0) {  // a turn past the series' range: the scalar reference
          const ClumpRotation r =
              rotate_clump(angmom[b], inv_inertia[b], bodies.orientation[b], dt);
          bodies.orientation[b] = r.q;
          omega[b] = r.omega;
        } else {
          bodies.orientation[b] = {batch.qw[i], batch.qx[i], batch.qy[i], batch.qz[i]};
          omega[b] = {batch.wx[i], batch.wy[i], batch.wz[i]};
        }
        max_d2 = std::max(max_d2, place_body_spheres(bodies, spheres, reference, b));
      }
    }
  }
  return max_d2;
}

void half_kick(BodyArrays& bodies, double dt) {
  const double h = 0.5 * dt;
  const int nb = bodies.size();
#pragma omp parallel for schedule(static) if (nb >= kParallelMin)
  for (int b = 0; b < nb; ++b) {
    if (bodies.fixed[b]) continue;
    bodies.velocity[b] += (h * bodies.inv_mass[b]) * bodies.force[b];
    if (bodies.template_index[b] < 0) {
      bodies.angular_velocity[b] += (h * bodies.inv_inertia[b].x) * bodies.torque[b];
    } else {
      bodies.angular_momentum[b] += h * bodies.torque[b];
      bodies.angular_velocity[b] = bodies.omega_from_angular_momentum(b);
    }
  }
}

double place_spheres(const BodyArrays& bodies, SphereArrays& spheres,
                     const std::vector<Vec3>& reference) {
  const int nb = bodies.size();
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2) if (nb >= kParallelMin)
  for (int b = 0; b < nb; ++b)
    max_d2 = std::max(max_d2, place_body_spheres(bodies, spheres, reference, b));
  return max_d2;
}

void drift_walls(std::vector<Wall>& walls, double dt) {
  for (Wall& w : walls) w.point += dt * w.velocity;
}

}  // namespace dem

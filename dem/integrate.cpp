#include "dem/integrate.hpp"

#include <algorithm>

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
                  const std::vector<Vec3>& reference) {
  const double h = 0.5 * dt;
  const int nb = bodies.size();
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
        if (bodies.fixed[b]) continue;  // never moves: its spheres stay where they were built
        bodies.velocity[b] += (h * bodies.inv_mass[b]) * bodies.force[b];
        bodies.position[b] += dt * bodies.velocity[b];
        if (bodies.template_index[b] < 0) {
          bodies.angular_velocity[b] += (h * bodies.inv_inertia[b].x) * bodies.torque[b];
        } else {
          // Rigid rotation with the full inertia: the world angular momentum takes the
          // torque half-kick; the orientation advances by the implicit midpoint rule
          // (clump_rotation.hpp), a batch of the block's clumps at a time.
          bodies.angular_momentum[b] += h * bodies.torque[b];
          batch.push(b, bodies.angular_momentum[b], bodies.inv_inertia[b], bodies.orientation[b]);
        }
      }
      if (batch.n > 0) rotate_clump_batch(batch, dt);
      for (int i = 0; i < batch.n; ++i) {
        const int b = batch.body[i];
        if (batch.large[i] != 0) {  // a turn past the series' range: the scalar reference
          const ClumpRotation r = rotate_clump(bodies.angular_momentum[b], bodies.inv_inertia[b],
                                               bodies.orientation[b], dt);
          bodies.orientation[b] = r.q;
          bodies.angular_velocity[b] = r.omega;
        } else {
          bodies.orientation[b] = {batch.qw[i], batch.qx[i], batch.qy[i], batch.qz[i]};
          bodies.angular_velocity[b] = {batch.wx[i], batch.wy[i], batch.wz[i]};
        }
      }
      for (int b = b0; b < b1; ++b)
        if (!bodies.fixed[b])
          max_d2 = std::max(max_d2, place_body_spheres(bodies, spheres, reference, b));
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

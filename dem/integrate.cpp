#include "dem/integrate.hpp"

#include <algorithm>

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
  const Quat& q = bodies.orientation[b];
  for (int s = first; s < first + bodies.n_spheres[b]; ++s) {
    spheres.position[s] = bodies.position[b] + rotate(q, spheres.offset[s]);
    if (tracked) max_d2 = std::max(max_d2, norm2(spheres.position[s] - reference[s]));
  }
  return max_d2;
}

}  // namespace

double kick_drift(BodyArrays& bodies, SphereArrays& spheres, double dt,
                  const std::vector<Vec3>& reference) {
  const double h = 0.5 * dt;
  const int nb = bodies.size();
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2) if (nb >= kParallelMin)
  for (int b = 0; b < nb; ++b) {
    if (bodies.fixed[b]) continue;  // never moves: its spheres stay where they were built
    bodies.velocity[b] += (h * bodies.inv_mass[b]) * bodies.force[b];
    bodies.position[b] += dt * bodies.velocity[b];
    if (bodies.template_index[b] < 0) {
      bodies.angular_velocity[b] += (h * bodies.inv_inertia[b].x) * bodies.torque[b];
    } else {
      // Rigid rotation with the full inertia: the world angular momentum takes the torque
      // half-kick; the orientation advances by the midpoint angular velocity (implicit
      // midpoint, two fixed-point passes), which keeps |L| exactly and the kinetic energy to
      // O(dt^2) without drift for a free body.
      bodies.angular_momentum[b] += h * bodies.torque[b];
      const Quat q0 = bodies.orientation[b];
      const Vec3& inv_i = bodies.inv_inertia[b];
      const Vec3 L = bodies.angular_momentum[b];
      auto omega_at = [&](const Quat& q) {
        return rotate(q, hadamard(inv_i, rotate_inverse(q, L)));
      };
      Vec3 w_mid = omega_at(q0);
      for (int it = 0; it < 2; ++it) {
        const Quat q_mid = normalized(quat_from_rotation_vector(h * w_mid) * q0);
        w_mid = omega_at(q_mid);
      }
      const Quat q1 = normalized(quat_from_rotation_vector(dt * w_mid) * q0);
      bodies.orientation[b] = q1;
      bodies.angular_velocity[b] = omega_at(q1);
    }
    max_d2 = std::max(max_d2, place_body_spheres(bodies, spheres, reference, b));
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

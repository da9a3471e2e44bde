// Angle of repose by a lifted cylinder (issue 14): spheres fill a cylinder standing on a
// rough floor of fixed spheres; the cylinder is lifted along its axis and the spheres slump
// into a heap. Rolling friction must steepen the heap. Soft spheres (E = 5 MPa) keep the
// time step large; the geometry, not the stiffness, sets the angle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "dem/system.hpp"

namespace dem {
namespace {

struct Heap {
  double height = 0;  ///< top of the highest sphere above the floor spheres' tops [m]
  double radius = 0;  ///< 90th percentile of the spheres' distance from the axis [m]
  double angle_deg() const { return std::atan(height / radius) * 180.0 / std::numbers::pi; }
};

Heap lifted_cylinder_heap(double rolling_friction) {
  MaterialTable m;
  const int soft = m.add({"soft", 2500.0, 5e6, 0.0, 0.3});
  m.set_interaction(soft, soft, {0.3, 0.5, rolling_friction});
  Settings s;
  System sys(s, m);
  const double r = 5e-3;
  // Rough floor: a square layer of fixed spheres, touching, on a plane.
  Wall plane;
  plane.name = "floor";
  plane.material = soft;
  plane.point = {0, 0, -r};
  sys.add_wall(plane);
  for (int i = -8; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j)
      sys.fix_body(sys.add_sphere(r, soft, {{2 * r * i, 2 * r * j, 0}, {}, {}, {}}));
  Wall tube;
  tube.name = "tube";
  tube.kind = WallKind::kCylinder;
  tube.material = soft;
  tube.point = {0, 0, 0};
  tube.radius = 0.025;
  tube.length = 0.12;
  const int w = sys.add_wall(tube);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const int first = sys.n_bodies();
  for (int layer = 0; layer < 12; ++layer)
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        if (i * i + j * j > 2) continue;
        const Vec3 x{0.0125 * i + 5e-4 * u(rng), 0.0125 * j + 5e-4 * u(rng),
                     2 * r + 0.0115 * layer};
        sys.add_sphere(r * (0.9 + 0.1 * u(rng)), soft, {x, {}, {}, {}});
      }
  sys.initialize();
  const double dt = sys.dt();
  sys.step(static_cast<int>(0.4 / dt));  // fill settles
  sys.set_wall_velocity(w, {0, 0, 0.1});
  sys.step(static_cast<int>(1.3 / dt));  // lift 0.13 m: past the top of the fill
  sys.set_wall_velocity(w, {});
  sys.step(static_cast<int>(0.6 / dt));  // heap comes to rest
  Heap h;
  std::vector<double> rho;
  for (int b = first; b < sys.n_bodies(); ++b) {
    const Vec3 x = sys.body_position()[b];
    h.height = std::max(h.height, x.z + sys.sphere_radius()[b] - r);
    rho.push_back(std::hypot(x.x, x.y));
  }
  std::sort(rho.begin(), rho.end());
  h.radius = rho[rho.size() * 9 / 10];
  return h;
}

TEST(LiftedCylinder, HeapAngleRisesWithRollingFrictionSlow) {
  const Heap free_rolling = lifted_cylinder_heap(0.0), resisted = lifted_cylinder_heap(0.3);
  std::printf(
      "heap: mu_r = 0: %.1f deg (H %.1f mm, R %.1f mm); mu_r = 0.3: %.1f deg (H %.1f mm, R %.1f "
      "mm)\n",
      free_rolling.angle_deg(), 1e3 * free_rolling.height, 1e3 * free_rolling.radius,
      resisted.angle_deg(), 1e3 * resisted.height, 1e3 * resisted.radius);
  EXPECT_GT(resisted.angle_deg(), free_rolling.angle_deg() + 5.0);
  EXPECT_GT(resisted.angle_deg(), 15.0);
}

}  // namespace
}  // namespace dem

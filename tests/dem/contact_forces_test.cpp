// The contact-force room alone: a static pair and a sphere on a wall carry the Hertz force,
// action equals reaction, the wall total is minus the sum on the spheres, and the forces
// do not depend on the thread count.
#include "dem/contact_forces.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "dem/contact_hertz_mindlin.hpp"
#include "test_util.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dem {
namespace {

struct Bed {
  BodyArrays bodies;
  SphereArrays spheres;
  std::vector<Wall> walls;
  MaterialTable materials = testing::study_materials();
  NeighbourList nl;
  ContactForces forces;

  void add_sphere(const Vec3& x, double r, const Vec3& v = {}, const Vec3& w = {}) {
    const double m = 2700.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r, i = 0.4 * m * r * r;
    const int b = bodies.size();
    bodies.position.push_back(x);
    bodies.velocity.push_back(v);
    bodies.angular_velocity.push_back(w);
    bodies.angular_momentum.push_back(i * w);
    bodies.force.push_back({});
    bodies.torque.push_back({});
    bodies.orientation.push_back({});
    bodies.mass.push_back(m);
    bodies.inv_mass.push_back(1 / m);
    bodies.inertia.push_back({i, i, i});
    bodies.inv_inertia.push_back({1 / i, 1 / i, 1 / i});
    bodies.first_sphere.push_back(spheres.size());
    bodies.n_spheres.push_back(1);
    bodies.template_index.push_back(-1);
    bodies.fixed.push_back(0);
    spheres.position.push_back(x);
    spheres.offset.push_back({});
    spheres.radius.push_back(r);
    spheres.body.push_back(b);
    spheres.material.push_back(0);
    spheres.single.push_back(1);
  }
  void evaluate(const Vec3& gravity = {}) {
    materials.mix();
    double r_max = 0;
    for (double r : spheres.radius) r_max = std::max(r_max, r);
    nl.set_skin(0.2e-3);
    nl.build(spheres, walls, r_max);
    forces.configure({ContactLaw::kHertzMindlin, RollingModel::kEdemCdt, 1e-7, gravity},
                     bodies.size(), static_cast<int>(walls.size()));
    forces.layout(nl, spheres, bodies.size());
    forces.pair_forces(nl, spheres, bodies, materials);
    forces.gather(nl, spheres, bodies, walls, materials);
  }
};

TEST(ContactForces, StaticPairCarriesTheHertzForceBothWays) {
  Bed bed;
  const double r = 2e-3, d = 4e-6;
  bed.add_sphere({0, 0, 0}, r);
  bed.add_sphere({2 * r - d, 0, 0}, r);
  bed.add_sphere({0.1, 0, 0}, r);  // far away: no force
  const Vec3 g{0, 0, -9.81};
  bed.evaluate(g);
  const double f = hertz_normal_force(d, r / 2, bed.materials.pair(0, 0).e_star);
  EXPECT_NEAR(bed.bodies.force[1].x, f, 1e-9 * f);
  EXPECT_EQ(bed.bodies.force[0].x, -bed.bodies.force[1].x);
  EXPECT_EQ(bed.bodies.force[0].z, bed.bodies.mass[0] * g.z);  // gravity added first
  EXPECT_EQ(bed.bodies.force[2].x, 0.0);
  EXPECT_EQ(norm(bed.bodies.torque[0]), 0.0);  // central force, no spin
  const std::vector<ContactRecord> c = bed.forces.records(bed.nl, bed.spheres, bed.walls);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].overlap, d, 1e-15);
  EXPECT_NEAR(std::abs(c[0].normal_force), f, 1e-9 * f);
  const double e = hertz_normal_energy(d, r / 2, bed.materials.pair(0, 0).e_star);
  EXPECT_NEAR(bed.forces.elastic_energy(bed.nl, bed.spheres, bed.walls, bed.materials), e,
              1e-9 * e);
}

TEST(ContactForces, WallTotalIsMinusTheForceOnTheSpheres) {
  Bed bed;
  bed.walls.push_back(testing::floor_plane());
  const double r = 2e-3;
  const double overlaps[3] = {1e-6, 3e-6, 0.0};
  for (int k = 0; k < 3; ++k) bed.add_sphere({0.01 * k, 0, r - overlaps[k]}, r);
  bed.evaluate();
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    const double f = hertz_normal_force(overlaps[k], r, bed.materials.pair(0, 1).e_star);
    EXPECT_NEAR(bed.bodies.force[k].z, f, 1e-9 * f + 1e-30);
    sum += bed.bodies.force[k].z;
  }
  EXPECT_NEAR(bed.forces.wall_force()[0].z, -sum, 1e-12 * sum);
}

TEST(ContactForces, ForcesDoNotDependOnTheThreadCount) {
#ifdef _OPENMP
  // Above the serial threshold, moving and spinning: the parallel loops really run.
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Bed bed;
    bed.walls.push_back(testing::floor_plane());
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int x = 0; x < 12; ++x)
      for (int y = 0; y < 12; ++y)
        for (int z = 0; z < 8; ++z)
          bed.add_sphere({3.9e-3 * x + 1e-5 * u(rng), 3.9e-3 * y, 1.95e-3 + 3.9e-3 * z},
                         2e-3 + 2e-5 * u(rng), {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)},
                         {u(rng), u(rng), u(rng)});
    bed.evaluate({0, 0, -9.81});
    return std::make_pair(bed.bodies.force, bed.bodies.torque);
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_GT(a.first.size(), 1000u);
  for (std::size_t k = 0; k < a.first.size(); ++k) {
    EXPECT_EQ(a.first[k].x, b.first[k].x);
    EXPECT_EQ(a.first[k].z, b.first[k].z);
    EXPECT_EQ(a.second[k].y, b.second[k].y);
  }
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

}  // namespace
}  // namespace dem

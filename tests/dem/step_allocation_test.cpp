// The step allocates nothing between neighbour rebuilds (dem/README.md): counted by
// replacing the global operator new in this test executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "dem/system.hpp"
#include "test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace dem {
namespace {

void expect_no_allocation_between_rebuilds(PairKernel kernel) {
  Settings s;
  s.pair_kernel = kernel;
  System sys(s, testing::study_materials());
  sys.add_wall(testing::floor_plane());
  Wall drum;
  drum.name = "drum";
  drum.kind = WallKind::kCylinder;
  drum.material = 1;
  drum.radius = 0.03;
  sys.add_wall(drum);
  BodyTemplate pair;
  pair.centers = {{-1e-3, 0, 0}, {1e-3, 0, 0}};
  pair.radii = {1.5e-3, 1.5e-3};
  const int t = sys.add_template(pair);
  // A resting layer of spheres and clumps, in contact with the floor and each other.
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y) {
      const Vec3 p{3.999e-3 * x - 0.014, 5e-3 * y - 0.017, 1.5e-3};
      if ((x + y) % 2)
        sys.add_sphere(1.5e-3, 0, {p, {}, {}, {}});
      else
        sys.add_clump(t, 0, {p, {}, {}, {}});
    }
  sys.initialize();
  sys.step(200);
  const long rebuilds = sys.n_rebuilds(), refreshes = sys.n_list_refreshes();
  const long before = g_allocations.load();
  sys.step(500);
  const long allocated = g_allocations.load() - before;
  ASSERT_EQ(sys.n_rebuilds(), rebuilds) << "the bed moved: the window saw a rebuild";
  ASSERT_EQ(sys.n_list_refreshes(), refreshes) << "the bed moved: the window saw a refresh";
  EXPECT_LT(sys.wall_force(0).z, 0.0);  // the layer rests on the floor
  EXPECT_EQ(allocated, 0);
}

TEST(Step, AllocatesNothingBetweenRebuilds) {
  expect_no_allocation_between_rebuilds(PairKernel::kScalar);
}

TEST(Step, AllocatesNothingBetweenRebuildsWithTheBatchKernel) {
  expect_no_allocation_between_rebuilds(PairKernel::kBatch);
}

}  // namespace
}  // namespace dem

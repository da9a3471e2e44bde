// Raw state save/restore: a run of 2N steps equals N steps, a saved state restored into a
// freshly built system, and N more steps, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <utility>

#include "dem/system.hpp"
#include "test_util.hpp"

namespace dem {
namespace {

using testing::study_materials;

System make_pile(unsigned seed) {
  Settings s;
  System sys(s, study_materials());
  Wall floor = testing::floor_plane();
  sys.add_wall(floor);
  Wall drum;
  drum.name = "drum";
  drum.kind = WallKind::kCylinder;
  drum.material = 1;
  drum.radius = 0.02;
  sys.add_wall(drum);
  Wall platen;
  platen.name = "platen";
  platen.material = 1;
  platen.point = {0, 0, 0.05};
  platen.normal = {0, 0, -1};
  platen.radius = 0.02;
  platen.velocity = {0, 0, -0.2};
  sys.add_wall(platen);
  BodyTemplate pair;
  pair.centers = {{-1e-3, 0, 0}, {1e-3, 0, 0}};
  pair.radii = {1.5e-3, 1.5e-3};
  const int t = sys.add_template(pair);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 120; ++k) {
    const Vec3 p{0.009 * u(rng), 0.009 * u(rng), 0.0025 + 0.00012 * k};
    if (k % 2)
      sys.add_sphere(1.5e-3 + 0.5e-3 * u(rng), 0, {p, {}, {0, 0, -0.5}, {}});
    else
      sys.add_clump(t, 0,
                    {p, quat_from_rotation_vector({u(rng), u(rng), u(rng)}), {0, 0, -0.5}, {}});
  }
  sys.initialize();
  return sys;
}

void expect_same(const System& a, const System& b) {
  ASSERT_EQ(a.n_bodies(), b.n_bodies());
  EXPECT_EQ(a.step_count(), b.step_count());
  for (int k = 0; k < a.n_bodies(); ++k) {
    EXPECT_EQ(a.body_position()[k].x, b.body_position()[k].x) << k;
    EXPECT_EQ(a.body_position()[k].z, b.body_position()[k].z) << k;
    EXPECT_EQ(a.body_velocity()[k].y, b.body_velocity()[k].y) << k;
    EXPECT_EQ(a.body_angular_velocity()[k].x, b.body_angular_velocity()[k].x) << k;
    EXPECT_EQ(a.body_orientation()[k].w, b.body_orientation()[k].w) << k;
  }
  for (int w = 0; w < a.n_walls(); ++w) {
    EXPECT_EQ(a.wall_force(w).z, b.wall_force(w).z);
    EXPECT_EQ(a.walls()[w].point.z, b.walls()[w].point.z);
  }
}

TEST(Checkpoint, RestoredRunIsBitwiseTheUninterruptedRun) {
  const int n = 10000;
  System straight = make_pile(3);
  straight.step(2 * n);

  System first = make_pile(3);
  first.step(n);
  const System::RawState saved = first.raw_state();
  System resumed = make_pile(3);
  resumed.restore(saved);
  resumed.step(n);
  expect_same(straight, resumed);
  // The pile really interacts, and tangential springs (contact history) were carried over.
  EXPECT_GT(straight.contacts().size(), 10u);
  int springs = 0;
  for (const Vec3& v : saved.pair_spring) springs += norm2(v) > 0;
  for (const Vec3& v : saved.wall_spring) springs += norm2(v) > 0;
  EXPECT_GT(springs, 5);
}

// step(n) makes a step's second half kick in the next step's pass (integrate.hpp); one call of
// 3000 steps, 3000 calls of one, and calls of odd lengths across the finite checks must give
// the same state bit for bit, velocities included.
TEST(Checkpoint, OneCallOfManyStepsIsBitwiseTheStepsOneByOne) {
  const int n = 3000;
  System whole = make_pile(5);
  whole.step(n);
  System single = make_pile(5);
  for (int k = 0; k < n; ++k) single.step(1);
  System odd = make_pile(5);
  for (int done = 0, len = 7; done < n; done += len, len = len * 3 % 997 + 1)
    odd.step(std::min(len, n - done));
  expect_same(whole, single);
  expect_same(whole, odd);
  for (int k = 0; k < whole.n_bodies(); ++k) {
    EXPECT_EQ(whole.body_velocity()[k].x, single.body_velocity()[k].x) << k;
    EXPECT_EQ(whole.body_velocity()[k].z, odd.body_velocity()[k].z) << k;
    EXPECT_EQ(whole.body_angular_velocity()[k].z, odd.body_angular_velocity()[k].z) << k;
  }
  EXPECT_GT(whole.contacts().size(), 10u);  // the pile interacts
}

// The per-step observers of step(n) (wall force sums, watched speeds) give bitwise what a
// caller gathers after each of n step(1) calls: the platen and floor forces summed in step
// order, and each watched body's largest speed at the step ends (clumps and spheres).
TEST(Checkpoint, StepObserversOfOneCallAreBitwiseThoseOfStepsOneByOne) {
  const int n = 2500;
  const std::vector<int32_t> watched = {0, 1, 7, 40, 119};
  System whole = make_pile(6);
  whole.reset_wall_force_sums();
  whole.watch_speeds(watched, {0.0, 0.0, 0.0, 0.0, 0.25});
  whole.step(n);
  System single = make_pile(6);
  std::vector<Vec3> sum(single.n_walls());
  std::vector<double> max_speed = {0.0, 0.0, 0.0, 0.0, 0.25};
  for (int k = 0; k < n; ++k) {
    single.step(1);
    for (int w = 0; w < single.n_walls(); ++w) sum[w] += single.wall_force(w);
    for (std::size_t b = 0; b < watched.size(); ++b)
      max_speed[b] = std::max(max_speed[b], norm(single.body_velocity()[watched[b]]));
  }
  for (int w = 0; w < whole.n_walls(); ++w) {
    EXPECT_EQ(whole.wall_force_sums()[w].x, sum[w].x) << w;
    EXPECT_EQ(whole.wall_force_sums()[w].z, sum[w].z) << w;
  }
  EXPECT_NE(sum[2].z, 0.0);  // the platen met the pile
  ASSERT_EQ(whole.watched_max_speeds().size(), watched.size());
  for (std::size_t b = 0; b < watched.size(); ++b)
    EXPECT_EQ(whole.watched_max_speeds()[b], max_speed[b]) << watched[b];
  EXPECT_GT(max_speed[0], 0.25);  // the drop speed, then the impacts: not the start value
  whole.reset_wall_force_sums();
  whole.reset_watched_speeds();
  EXPECT_EQ(whole.wall_force_sums()[2].z, 0.0);
  EXPECT_EQ(whole.watched_max_speeds()[1], 0.0);
  EXPECT_THROW(whole.watch_speeds({0, 120}), std::out_of_range);
  EXPECT_THROW(whole.watch_speeds({0, 1}, {0.0}), std::invalid_argument);
}

TEST(Checkpoint, RestoreRefusesAStateOfAnotherSystem) {
  System a = make_pile(3);
  System::RawState s = a.raw_state();
  s.pos.pop_back();
  EXPECT_THROW(a.restore(s), std::invalid_argument);
}

// Contact history by key, for comparing two runs' springs.
std::map<std::pair<int, int>, Vec3> springs_by_key(const System::RawState& s) {
  std::map<std::pair<int, int>, Vec3> m;
  for (std::size_t k = 0; k < s.pair_i.size(); ++k)
    if (norm2(s.pair_spring[k]) > 0) m[{s.pair_i[k], s.pair_j[k]}] = s.pair_spring[k];
  for (std::size_t k = 0; k < s.wall_sphere.size(); ++k)
    if (norm2(s.wall_spring[k]) > 0) m[{s.wall_sphere[k], -1 - s.wall_index[k]}] = s.wall_spring[k];
  return m;
}

TEST(Checkpoint, RestartWithTangentialSpringsReproducesTheContinuousRunBitwise) {
  // Restarts at many points of a pile in full motion (contacts forming and ending, sliding
  // and sticking): bodies, walls and every tangential spring equal the continuous run's
  // bit for bit, also a few steps after the restart, when contacts that were touching at
  // the save have just ended.
  System straight = make_pile(8);
  System probe = make_pile(8);
  int compared = 0;
  for (int save = 1500; save <= 6000; save += 1500) {
    probe.step(save - static_cast<int>(probe.step_count()));
    const System::RawState saved = probe.raw_state();
    System resumed = make_pile(8);
    resumed.restore(saved);
    for (int extra : {1, 7, 300}) {
      resumed.step(extra - static_cast<int>(resumed.step_count() - save));
      straight.step(static_cast<int>(resumed.step_count() - straight.step_count()));
      expect_same(straight, resumed);
      const auto a = springs_by_key(straight.raw_state()), b = springs_by_key(resumed.raw_state());
      ASSERT_EQ(a.size(), b.size()) << "save " << save << " +" << extra;
      for (const auto& [key, v] : a) {
        ASSERT_TRUE(b.count(key));
        EXPECT_EQ(v.x, b.at(key).x);
        EXPECT_EQ(v.y, b.at(key).y);
        EXPECT_EQ(v.z, b.at(key).z);
      }
      compared += static_cast<int>(a.size());
    }
    // straight is now ahead of probe; rebuild it to stay at the next save point's start.
    straight = make_pile(8);
  }
  EXPECT_GT(compared, 100);
}

// Ten pairs of spheres in oblique, frictional impacts, their contacts starting 4 steps
// apart: a save at step 60 catches several mid-contact, with sliding or sticking springs.
System oblique_pairs() {
  Settings s;
  s.gravity = {0, 0, 0};
  s.dt = 4e-7;
  // Elastic (e = 1): no attractive tail, so a contact ends with a non-zero spring (with
  // damping the Coulomb cap has already zeroed it when F_n turned negative).
  System sys(s, study_materials(1.0, 0.44, 0.0));
  const double r = 2e-3;
  for (int k = 0; k < 10; ++k) {
    const Vec3 c{0.02 * k, 0, 0};
    const double gap = 1e-6 * (1 + 1.6 * k);  // closes at 1 m/s in (1 + 1.6 k) us
    sys.add_sphere(r, 0, {c + Vec3{-r - gap / 2, 0, 0}, {}, {0.5, 0.15, 0}, {}});
    sys.add_sphere(r, 0, {c + Vec3{r + gap / 2, 0, 0}, {}, {-0.5, -0.15, 0}, {}});
  }
  sys.initialize();
  return sys;
}

TEST(Checkpoint, ContactsEndingJustAfterARestartLeaveTheSameSpringsAsTheContinuousRun) {
  // Saves at every step through the impacts, so that for each contact there is a save one
  // step before it ends: the restarted run must clear that spring exactly when the
  // continuous run does.
  System straight = oblique_pairs();
  std::vector<System::RawState> states;
  int touching = 0;
  for (int k = 0; k < 80; ++k) {
    states.push_back(straight.raw_state());
    for (const Vec3& v : states.back().pair_spring) touching += norm2(v) > 0;
    straight.step();
  }
  ASSERT_GE(touching, 50);  // the saves catch contacts with history
  straight.step(40);
  for (int save = 1; save < 80; ++save) {
    System resumed = oblique_pairs();
    resumed.restore(states[save]);
    System reference = oblique_pairs();
    reference.step(save);
    for (int extra = 0; extra < 3; ++extra) {
      reference.step();
      resumed.step();
      const auto a = springs_by_key(reference.raw_state());
      const auto b = springs_by_key(resumed.raw_state());
      ASSERT_EQ(a.size(), b.size()) << "save " << save << " + " << extra + 1;
      for (const auto& [key, v] : a) {
        ASSERT_TRUE(b.count(key));
        EXPECT_EQ(v.x, b.at(key).x);
        EXPECT_EQ(v.y, b.at(key).y);
      }
    }
    resumed.step(static_cast<int>(straight.step_count() - resumed.step_count()));
    expect_same(straight, resumed);
  }
  EXPECT_TRUE(springs_by_key(straight.raw_state()).empty());  // every impact is over
}

}  // namespace
}  // namespace dem

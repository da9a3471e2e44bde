// The neighbour list alone: every pair within reach is listed, springs survive a rebuild by
// pair, the skin/2 rebuild rule, wall candidates, and saved history put back by key.
#include "dem/neighbour_list.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>

namespace dem {
namespace {

/// n spheres of radii in [1, 3] mm scattered in a 30 mm box (overlaps allowed), one body
/// each except that spheres 2k and 2k+1 share a body when `pairs_share_bodies`.
SphereArrays random_spheres(int n, unsigned seed, bool pairs_share_bodies = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SphereArrays s;
  for (int k = 0; k < n; ++k) {
    s.position.push_back({0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng)});
    s.offset.push_back({});
    s.radius.push_back(1e-3 + 2e-3 * u(rng));
    s.body.push_back(pairs_share_bodies ? k / 2 : k);
    s.material.push_back(0);
    s.single.push_back(pairs_share_bodies ? 0 : 1);
  }
  return s;
}

double max_radius(const SphereArrays& s) {
  double r = 0;
  for (double x : s.radius) r = std::max(r, x);
  return r;
}

std::set<std::pair<int, int>> listed_pairs(const NeighbourList& nl) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i + 1 < static_cast<int>(nl.pair_start().size()); ++i)
    for (int k = nl.pair_start()[i]; k < nl.pair_start()[i + 1]; ++k)
      out.insert({i, nl.pair_j()[k]});
  return out;
}

TEST(NeighbourList, ListsExactlyThePairsWithinReachOfDifferentBodies) {
  for (bool clumps : {false, true}) {
    const SphereArrays s = random_spheres(400, 7, clumps);
    NeighbourList nl;
    nl.set_skin(0.5e-3);
    nl.build(s, {}, max_radius(s));
    std::set<std::pair<int, int>> expected;
    long overlapping = 0;
    for (int i = 0; i < s.size(); ++i)
      for (int j = i + 1; j < s.size(); ++j) {
        if (s.body[i] == s.body[j]) continue;
        const double d = norm(s.position[i] - s.position[j]);
        if (d < s.radius[i] + s.radius[j] + 0.5e-3) expected.insert({i, j});
        if (d < s.radius[i] + s.radius[j]) ++overlapping;
      }
    ASSERT_GT(overlapping, 50);  // the test means something
    EXPECT_EQ(listed_pairs(nl), expected) << "clumps " << clumps;
    EXPECT_EQ(nl.n_overlapping_pairs(s), overlapping);
    // Rows are sorted by j (the fixed order of the sums).
    for (int i = 0; i < s.size(); ++i)
      for (int k = nl.pair_start()[i] + 1; k < nl.pair_start()[i + 1]; ++k)
        EXPECT_LT(nl.pair_j()[k - 1], nl.pair_j()[k]);
  }
}

TEST(NeighbourList, DiluteCloudIsFoundWithACoarsenedGrid) {
  // Two touching spheres 10 m away from a third: the grid is coarsened, pairs still found.
  SphereArrays s = random_spheres(3, 1);
  s.position = {{0, 0, 0}, {1.5e-3, 0, 0}, {10, 10, 10}};
  s.radius = {1e-3, 1e-3, 1e-3};
  NeighbourList nl;
  nl.set_skin(1e-4);
  nl.build(s, {}, 1e-3);
  EXPECT_EQ(listed_pairs(nl), (std::set<std::pair<int, int>>{{0, 1}}));
}

TEST(NeighbourList, SpringsAreCarriedOverARebuildByPair) {
  SphereArrays s = random_spheres(300, 3);
  NeighbourList nl;
  nl.set_skin(0.5e-3);
  nl.build(s, {}, max_radius(s));
  // Mark every listed pair with a spring that names it.
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.pair_start()[i]; k < nl.pair_start()[i + 1]; ++k)
      nl.pair_spring()[k] = {double(i), double(nl.pair_j()[k]), 1.0};
  const std::set<std::pair<int, int>> before = listed_pairs(nl);
  // Shift sphere 0 far away and the rest a little: the lists change, kept pairs keep springs.
  s.position[0] = {1.0, 1.0, 1.0};
  for (int k = 1; k < s.size(); ++k) s.position[k] += Vec3{1e-4 * (k % 3), 0, -2e-4 * (k % 2)};
  nl.build(s, {}, max_radius(s));
  EXPECT_EQ(nl.n_rebuilds(), 2);
  int kept = 0, fresh = 0;
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.pair_start()[i]; k < nl.pair_start()[i + 1]; ++k) {
      const int j = nl.pair_j()[k];
      const Vec3 sp = nl.pair_spring()[k];
      if (before.count({i, j})) {
        ++kept;
        EXPECT_EQ(sp.x, double(i));
        EXPECT_EQ(sp.y, double(j));
        EXPECT_EQ(nl.pair_active()[k], 1);  // a carried spring is a live contact
      } else {
        ++fresh;
        EXPECT_EQ(norm2(sp), 0.0);
        EXPECT_EQ(nl.pair_active()[k], 0);
      }
    }
  EXPECT_GT(kept, 100);
  EXPECT_GT(fresh, 0);
  for (const auto& [i, j] : listed_pairs(nl)) EXPECT_NE(i, 0);  // sphere 0 left everyone
}

TEST(NeighbourList, RebuildRuleIsHalfTheSkinForSpheresAndWalls) {
  const SphereArrays s = random_spheres(10, 5);
  Wall floor;
  floor.name = "floor";
  std::vector<Wall> walls{floor};
  NeighbourList nl;
  const double skin = 0.4e-3;
  nl.set_skin(skin);
  EXPECT_FALSE(nl.built());
  nl.build(s, walls, max_radius(s));
  EXPECT_TRUE(nl.built());
  // One level (inner skin = skin): a sphere past skin/2 means a rebuild, never a refresh.
  EXPECT_EQ(nl.rebuild_kind(0.49 * 0.49 * skin * skin, walls, s), ListUpdate::kNone);
  EXPECT_EQ(nl.rebuild_kind(0.51 * 0.51 * skin * skin, walls, s), ListUpdate::kRebuild);
  walls[0].point.z += 0.49 * skin;
  EXPECT_EQ(nl.rebuild_kind(0.0, walls, s), ListUpdate::kNone);
  walls[0].point.z += 0.02 * skin;
  EXPECT_EQ(nl.rebuild_kind(0.0, walls, s), ListUpdate::kRebuild);
}

TEST(NeighbourList, TwoLevelsRefreshThePairTableAndRebuildPastTheMargin) {
  SphereArrays s = random_spheres(300, 9);
  const double skin = 0.8e-3, inner = 0.2e-3;
  NeighbourList nl;
  nl.set_skin(skin, inner);
  EXPECT_EQ(nl.inner_skin(), inner);
  nl.build(s, {}, max_radius(s));
  // The table holds exactly the pairs within r_i + r_j + inner; the outer list more.
  std::set<std::pair<int, int>> expected;
  for (int i = 0; i < s.size(); ++i)
    for (int j = i + 1; j < s.size(); ++j)
      if (norm(s.position[i] - s.position[j]) < s.radius[i] + s.radius[j] + inner)
        expected.insert({i, j});
  EXPECT_EQ(listed_pairs(nl), expected);
  EXPECT_GT(nl.n_outer_pairs(), expected.size() + 50);
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.pair_start()[i]; k < nl.pair_start()[i + 1]; ++k)
      nl.pair_spring()[k] = {double(i), double(nl.pair_j()[k]), 1.0};
  // Past inner/2 since the refresh: a refresh while every sphere is within (skin - inner)/2
  // = 0.3 mm of its outer-build place, a rebuild beyond.
  const double past = 0.51 * 0.51 * inner * inner;
  EXPECT_EQ(nl.rebuild_kind(0.49 * 0.49 * inner * inner, {}, s), ListUpdate::kNone);
  EXPECT_EQ(nl.rebuild_kind(past, {}, s), ListUpdate::kRefresh);
  SphereArrays moved = s;
  moved.position[5].x += 0.29e-3;
  EXPECT_EQ(nl.rebuild_kind(past, {}, moved), ListUpdate::kRefresh);
  moved.position[5].x += 0.02e-3;
  EXPECT_EQ(nl.rebuild_kind(past, {}, moved), ListUpdate::kRebuild);
  // A refresh carries springs and touching flags of the pairs that stay.
  for (std::size_t k = 0; k < nl.pair_active().size(); ++k) nl.pair_active()[k] = k % 2;
  std::set<std::pair<int, int>> flagged;
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.pair_start()[i]; k < nl.pair_start()[i + 1]; ++k)
      if (nl.pair_active()[k]) flagged.insert({i, nl.pair_j()[k]});
  moved.position[5].x -= 0.2e-3;
  nl.refresh(moved);
  EXPECT_EQ(nl.n_refreshes(), 1);
  EXPECT_EQ(nl.n_rebuilds(), 1);
  int kept = 0;
  for (int i = 0; i < s.size(); ++i)
    for (int k = nl.pair_start()[i]; k < nl.pair_start()[i + 1]; ++k) {
      const int j = nl.pair_j()[k];
      if (expected.count({i, j})) {
        ++kept;
        EXPECT_EQ(nl.pair_spring()[k].x, double(i));
        EXPECT_EQ(nl.pair_spring()[k].y, double(j));
        EXPECT_EQ(nl.pair_active()[k], flagged.count({i, j}));
      } else {
        EXPECT_EQ(norm2(nl.pair_spring()[k]), 0.0);
        EXPECT_EQ(nl.pair_active()[k], 0);
      }
    }
  EXPECT_GT(kept, 100);
}

TEST(NeighbourList, TwoLevelsNeverMissATouchingPairWhileSpheresWander) {
  // Random walks with the rule applied every step: every overlapping pair is in the table.
  SphereArrays s = random_spheres(250, 4);
  std::mt19937 rng(17);
  std::normal_distribution<double> step(0.0, 0.02e-3);
  const double skin = 0.6e-3;
  NeighbourList nl;
  nl.set_skin(skin, 0.25 * skin);
  nl.build(s, {}, max_radius(s));
  long checked = 0;
  for (int t = 0; t < 400; ++t) {
    for (Vec3& p : s.position) p += Vec3{step(rng), step(rng), step(rng)};
    double d2 = 0;
    for (int k = 0; k < s.size(); ++k)
      d2 = std::max(d2, norm2(s.position[k] - nl.positions_at_build()[k]));
    const ListUpdate u = nl.rebuild_kind(d2, {}, s);
    if (u == ListUpdate::kRebuild) nl.build(s, {}, max_radius(s));
    if (u == ListUpdate::kRefresh) nl.refresh(s);
    const std::set<std::pair<int, int>> listed = listed_pairs(nl);
    for (int i = 0; i < s.size(); ++i)
      for (int j = i + 1; j < s.size(); ++j)
        if (norm(s.position[i] - s.position[j]) < s.radius[i] + s.radius[j]) {
          ASSERT_TRUE(listed.count({i, j})) << "step " << t << ": pair " << i << ", " << j;
          ++checked;
        }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(nl.n_refreshes(), 5);  // both levels were exercised
  EXPECT_GT(nl.n_rebuilds(), 2);
}

TEST(NeighbourList, WallCandidatesAreTheWallsWithinTheSkin) {
  SphereArrays s = random_spheres(4, 2);
  s.radius = {1e-3, 1e-3, 1e-3, 1e-3};
  // Heights above the floor: touching, within the skin, beyond it; the last one beyond a
  // disk platen's edge.
  s.position = {{0, 0, 0.9e-3}, {0.01, 0, 1.3e-3}, {0.02, 0, 1.6e-3}, {0.05, 0, 1.0e-3}};
  Wall floor;
  floor.name = "floor";
  Wall disk = floor;
  disk.name = "disk";
  disk.radius = 0.03;
  NeighbourList nl;
  nl.set_skin(0.5e-3);
  nl.build(s, {floor, disk}, 1e-3);
  const std::vector<int32_t>& start = nl.wall_start();
  auto walls_of = [&](int sp) {
    return std::vector<int32_t>(nl.wall_id().begin() + start[sp],
                                nl.wall_id().begin() + start[sp + 1]);
  };
  EXPECT_EQ(walls_of(0), (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(walls_of(1), (std::vector<int32_t>{0, 1}));
  EXPECT_TRUE(walls_of(2).empty());
  EXPECT_EQ(walls_of(3), (std::vector<int32_t>{0}));
}

TEST(NeighbourList, SavedHistoryIsPutBackByKeyOnAFreshList) {
  const SphereArrays s = random_spheres(200, 11);
  Wall floor;
  floor.name = "floor";
  floor.point = {0, 0, 0.004};
  NeighbourList nl;
  nl.set_skin(0.5e-3);
  nl.build(s, {floor}, max_radius(s));
  for (std::size_t k = 0; k < nl.n_pairs(); ++k) nl.pair_spring()[k] = {1e-6 * double(k), 0, 0};
  for (std::size_t k = 0; k < nl.wall_spring().size(); ++k)
    nl.wall_spring()[k] = {0, 2e-6 * double(k + 1), 0};
  ASSERT_GT(nl.wall_spring().size(), 5u);
  const ContactHistory saved = nl.history();
  NeighbourList fresh;
  fresh.set_skin(0.8e-3);  // another skin: more pairs, same keys found
  fresh.build(s, {floor}, max_radius(s));
  ASSERT_GT(fresh.n_pairs(), nl.n_pairs());
  fresh.restore_history(saved);
  const ContactHistory back = fresh.history();
  std::size_t matched = 0;
  for (std::size_t a = 0, b = 0; a < saved.pair_i.size(); ++a) {
    while (back.pair_i[b] != saved.pair_i[a] || back.pair_j[b] != saved.pair_j[a]) ++b;
    EXPECT_EQ(back.pair_spring[b].x, saved.pair_spring[a].x);
    ++matched;
  }
  EXPECT_EQ(matched, saved.pair_i.size());
  std::size_t walls_matched = 0;
  for (std::size_t a = 0, b = 0; a < saved.wall_sphere.size(); ++a) {
    while (back.wall_sphere[b] != saved.wall_sphere[a] || back.wall_index[b] != saved.wall_index[a])
      ++b;
    EXPECT_EQ(back.wall_spring[b].y, saved.wall_spring[a].y);
    ++walls_matched;
  }
  EXPECT_EQ(walls_matched, saved.wall_sphere.size());
}

}  // namespace
}  // namespace dem

// The cell list alone: every point closer than the cell edge is visited, and a dilute cloud
// gets a bounded grid.
#include "dem/cell_list.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace dem {
namespace {

TEST(CellList, VisitsEveryPointCloserThanTheEdgeOnce) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> p;
  for (int k = 0; k < 500; ++k) p.push_back({0.05 * u(rng), 0.02 * u(rng), 0.03 * u(rng)});
  CellList cells;
  const double edge = 4e-3;
  cells.build(p, edge);
  EXPECT_GE(cells.edge(), edge);
  for (int i = 0; i < static_cast<int>(p.size()); ++i) {
    std::vector<int> seen(p.size(), 0);
    cells.for_each_near(i, [&](int j) { ++seen[j]; });
    EXPECT_EQ(seen[i], 1);
    for (std::size_t j = 0; j < p.size(); ++j) {
      EXPECT_LE(seen[j], 1);
      if (norm(p[j] - p[i]) < edge) {
        EXPECT_EQ(seen[j], 1) << i << " " << j;
      }
    }
  }
  cells.release();
  EXPECT_EQ(cells.memory_bytes(), 0u);
}

TEST(CellList, DiluteCloudGetsAtMostFourCellsPerPointPlus64) {
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  CellList cells;
  cells.build(p, 1e-3);
  EXPECT_LE(cells.n_cells(), 4 * 4 + 64);
  EXPECT_GT(cells.edge(), 1e-3);
  int visited = 0;
  cells.for_each_near(0, [&](int) { ++visited; });
  EXPECT_GE(visited, 1);
}

}  // namespace
}  // namespace dem

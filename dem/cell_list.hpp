#pragma once
/// \file Uniform cell list over the bounding box of a point set, built by a counting sort.
/// Scratch of a neighbour-list build: it holds memory only between build() and release().

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

class CellList {
 public:
  /// Bins `points` into cubic cells of edge >= min_edge [m] over their bounding box. A
  /// dilute cloud would need a huge grid: the edge grows by 1.25x until there are at most
  /// 4 n + 64 cells. \pre points finite, min_edge > 0.
  void build(const std::vector<Vec3>& points, double min_edge);

  /// Calls f(j) for every point j in the cell of point i and its (up to) 26 neighbours,
  /// i included. Any two points closer than the cell edge are visited. Order: cells by
  /// (z, y, x), points of a cell by index.
  template <class F>
  void for_each_near(int i, F&& f) const {
    const int c = point_cell_[i];
    const int cx = c % nx_, cy = (c / nx_) % ny_, cz = c / (nx_ * ny_);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= nz_) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= ny_) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx;
          if (x < 0 || x >= nx_) continue;
          const int cell = (z * ny_ + y) * nx_ + x;
          for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) f(sorted_[k]);
        }
      }
    }
  }

  /// Cell edge of the last build [m] and the grid size.
  double edge() const { return edge_; }
  int n_cells() const { return nx_ * ny_ * nz_; }
  /// Gives the memory back until the next build.
  void release();
  std::size_t memory_bytes() const;

 private:
  std::vector<int32_t> cell_start_, sorted_, point_cell_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  double edge_ = 0.0;
};

}  // namespace dem

#include "dem/cell_list.hpp"

#include <algorithm>

namespace dem {

void CellList::build(const std::vector<Vec3>& points, double min_edge) {
  const int n = static_cast<int>(points.size());
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  double h = min_edge;
  auto cells_for = [&](double edge, int axis) {
    return std::max(1, static_cast<int>((hi[axis] - lo[axis]) / edge) + 1);
  };
  while (static_cast<double>(cells_for(h, 0)) * cells_for(h, 1) * cells_for(h, 2) > 4.0 * n + 64.0)
    h *= 1.25;
  nx_ = cells_for(h, 0);
  ny_ = cells_for(h, 1);
  nz_ = cells_for(h, 2);
  edge_ = h;
  const double inv_h = 1.0 / h;
  const int n_cells = nx_ * ny_ * nz_;
  point_cell_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (int s = 0; s < n; ++s) {
    const int cx = std::min(nx_ - 1, static_cast<int>((points[s].x - lo.x) * inv_h));
    const int cy = std::min(ny_ - 1, static_cast<int>((points[s].y - lo.y) * inv_h));
    const int cz = std::min(nz_ - 1, static_cast<int>((points[s].z - lo.z) * inv_h));
    point_cell_[s] = (cz * ny_ + cy) * nx_ + cx;
    ++cell_start_[point_cell_[s] + 1];
  }
  for (int c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  std::vector<int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int s = 0; s < n; ++s) sorted_[fill[point_cell_[s]]++] = s;
}

void CellList::release() {
  std::vector<int32_t>().swap(cell_start_);
  std::vector<int32_t>().swap(sorted_);
  std::vector<int32_t>().swap(point_cell_);
}

std::size_t CellList::memory_bytes() const {
  return (cell_start_.capacity() + sorted_.capacity() + point_cell_.capacity()) * sizeof(int32_t);
}

}  // namespace dem

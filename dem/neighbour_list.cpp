#include "dem/neighbour_list.hpp"

#include <algorithm>
#include <utility>

namespace dem {

void NeighbourList::build(const SphereArrays& spheres, const std::vector<Wall>& walls,
                          double max_radius) {
  ++n_rebuilds_;
  build_pairs(spheres, max_radius);
  build_wall_candidates(spheres, walls);
  pos_at_build_ = spheres.position;
}

void NeighbourList::build_pairs(const SphereArrays& spheres, double max_radius) {
  const int n = spheres.size();
  const std::vector<Vec3>& pos = spheres.position;
  const std::vector<double>& rad = spheres.radius;
  const std::vector<int32_t>& body = spheres.body;
  // Cell edge >= largest diameter + skin: every listed pair lies in neighbouring cells.
  cells_.build(pos, 2.0 * max_radius + skin_);

  // Candidate pairs i < j of different bodies within r_i + r_j + skin, CSR by i, j ascending.
  std::vector<int32_t> new_start(n + 1, 0);
  std::vector<int32_t> new_j;
  new_j.reserve(pair_j_.size() + n);
  std::vector<int32_t> row;
  for (int i = 0; i < n; ++i) {
    row.clear();
    const Vec3 pi = pos[i];
    const double ri = rad[i];
    const int bi = body[i];
    cells_.for_each_near(i, [&](int j) {
      if (j <= i || body[j] == bi) return;
      const double cut = ri + rad[j] + skin_;
      if (norm2(pos[j] - pi) < cut * cut) row.push_back(j);
    });
    std::sort(row.begin(), row.end());
    new_j.insert(new_j.end(), row.begin(), row.end());
    new_start[i + 1] = static_cast<int32_t>(new_j.size());
  }
  // The cell list is scratch: give its memory back until the next build.
  cells_.release();

  // Carry the tangential springs of pairs that stay in the list (both rows sorted by j).
  const std::size_t np = new_j.size();
  std::vector<Vec3> new_spring(np, Vec3{});
  if (!pair_start_.empty()) {
    for (int i = 0; i < n; ++i) {
      int a = pair_start_[i];
      const int a_end = pair_start_[i + 1];
      for (int k = new_start[i]; k < new_start[i + 1] && a < a_end; ++k) {
        while (a < a_end && pair_j_[a] < new_j[k]) ++a;
        if (a < a_end && pair_j_[a] == new_j[k]) new_spring[k] = pair_spring_[a];
      }
    }
  }
  pair_start_ = std::move(new_start);
  pair_j_ = std::move(new_j);
  pair_spring_ = std::move(new_spring);
  // New springs are zero; a pair is active once its spheres overlap.
  pair_active_.assign(np, 0);
  for (std::size_t k = 0; k < np; ++k) pair_active_[k] = norm2(pair_spring_[k]) > 0.0;
}

void NeighbourList::build_wall_candidates(const SphereArrays& spheres,
                                          const std::vector<Wall>& walls) {
  const int n = spheres.size();
  const int nw = static_cast<int>(walls.size());
  // Cylinders lengthened by the skin, so that a sphere that may reach a wall before the next
  // build is a candidate near their ends. (A disc's gap is a distance to its nearest point,
  // rim included, so the sphere radius plus the skin already covers it.)
  std::vector<Wall> wide = walls;
  for (Wall& w : wide) {
    if (w.kind == WallKind::kCylinder && w.length > 0.0) {
      w.point -= skin_ * w.normal;
      w.length += 2.0 * skin_;
    }
  }
  std::vector<int32_t> start(n + 1, 0), ids;
  ids.reserve(wall_id_.size() + 16);
  for (int s = 0; s < n; ++s) {
    for (int w = 0; w < nw; ++w)
      if (wall_gap(wide[w], spheres.position[s], spheres.radius[s] + skin_).overlap > 0.0)
        ids.push_back(w);
    start[s + 1] = static_cast<int32_t>(ids.size());
  }
  std::vector<Vec3> spring(ids.size(), Vec3{});
  if (!wall_start_.empty()) {
    for (int s = 0; s < n; ++s) {
      int a = wall_start_[s];
      for (int k = start[s]; k < start[s + 1]; ++k) {
        while (a < wall_start_[s + 1] && wall_id_[a] < ids[k]) ++a;
        if (a < wall_start_[s + 1] && wall_id_[a] == ids[k]) spring[k] = wall_spring_[a];
      }
    }
  }
  wall_start_ = std::move(start);
  wall_id_ = std::move(ids);
  wall_spring_ = std::move(spring);
  wall_point_at_build_.clear();
  for (const Wall& w : walls) wall_point_at_build_.push_back(w.point);
}

bool NeighbourList::needs_rebuild(double max_sphere_d2, const std::vector<Wall>& walls) const {
  double wall_d2 = 0.0;
  for (std::size_t w = 0; w < walls.size() && w < wall_point_at_build_.size(); ++w)
    wall_d2 = std::max(wall_d2, norm2(walls[w].point - wall_point_at_build_[w]));
  return std::max(max_sphere_d2, wall_d2) > 0.25 * skin_ * skin_;
}

void NeighbourList::forget() {
  pos_at_build_.clear();
  pair_start_.clear();
  wall_start_.clear();
}

void NeighbourList::restore_history(const ContactHistory& h) {
  const int n = static_cast<int>(wall_start_.size()) - 1;
  // Wall springs by (sphere, wall); both lists are sorted by sphere then wall.
  std::size_t a = 0;
  for (int sp = 0; sp < n; ++sp)
    for (int slot = wall_start_[sp]; slot < wall_start_[sp + 1]; ++slot) {
      while (
          a < h.wall_sphere.size() &&
          (h.wall_sphere[a] < sp || (h.wall_sphere[a] == sp && h.wall_index[a] < wall_id_[slot])))
        ++a;
      if (a < h.wall_sphere.size() && h.wall_sphere[a] == sp && h.wall_index[a] == wall_id_[slot])
        wall_spring_[slot] = h.wall_spring[a];
    }
  // Pair springs by (i, j): CSR of the saved pairs, then a merge per row.
  std::vector<int32_t> saved_start(n + 1, 0);
  for (std::size_t k = 0; k < h.pair_i.size(); ++k) ++saved_start[h.pair_i[k] + 1];
  for (int i = 0; i < n; ++i) saved_start[i + 1] += saved_start[i];
  for (int i = 0; i < n; ++i) {
    int b = saved_start[i];
    for (int k = pair_start_[i]; k < pair_start_[i + 1] && b < saved_start[i + 1]; ++k) {
      while (b < saved_start[i + 1] && h.pair_j[b] < pair_j_[k]) ++b;
      if (b < saved_start[i + 1] && h.pair_j[b] == pair_j_[k]) pair_spring_[k] = h.pair_spring[b];
    }
  }
  // A restored spring belongs to a contact that was touching: flag it as the build does for
  // carried springs, so that if it ends at the next step its spring is cleared exactly as in
  // the uninterrupted run.
  for (std::size_t k = 0; k < pair_spring_.size(); ++k)
    pair_active_[k] = norm2(pair_spring_[k]) > 0.0;
}

ContactHistory NeighbourList::history() const {
  ContactHistory h;
  const int n = static_cast<int>(pair_start_.size()) - 1;
  h.pair_i.reserve(pair_j_.size());
  for (int i = 0; i < n; ++i)
    for (int k = pair_start_[i]; k < pair_start_[i + 1]; ++k) h.pair_i.push_back(i);
  h.pair_j = pair_j_;
  h.pair_spring = pair_spring_;
  for (int sp = 0; sp < n; ++sp)
    for (int slot = wall_start_[sp]; slot < wall_start_[sp + 1]; ++slot) {
      h.wall_sphere.push_back(sp);
      h.wall_index.push_back(wall_id_[slot]);
    }
  h.wall_spring = wall_spring_;
  return h;
}

long NeighbourList::n_overlapping_pairs(const SphereArrays& spheres) const {
  long count = 0;
  const int n = static_cast<int>(pair_start_.size()) - 1;
  for (int i = 0; i < n; ++i)
    for (int k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const int j = pair_j_[k];
      const double sum = spheres.radius[i] + spheres.radius[j];
      if (norm2(spheres.position[i] - spheres.position[j]) < sum * sum) ++count;
    }
  return count;
}

std::size_t NeighbourList::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(pair_start_) + bytes(pair_j_) + bytes(pair_active_) + bytes(pair_spring_) +
         bytes(wall_start_) + bytes(wall_id_) + bytes(wall_spring_) + bytes(pos_at_build_) +
         bytes(wall_point_at_build_) + cells_.memory_bytes();
}

}  // namespace dem

#include "dem/neighbour_list.hpp"

#include <algorithm>
#include <utility>

#include "dem/parallel.hpp"

namespace dem {
namespace {

/// Rows of the builds' chunks: each chunk fills a list of its own and the lists are joined
/// in chunk order, so the result is that of one serial pass whatever the thread count and
/// schedule. Dynamic chunks: a row's cost varies with its sphere's size (a 2 mm fine scans the
/// cells of the largest sphere), and the rows of a polydisperse bed are not in size order.
constexpr int kBuildChunk = 1024;

/// CSR lists of n rows: row_of(i, out) appends row i's entries to `out`. Rows in chunks over
/// the threads, each chunk into its own list, joined in chunk order; start gets the offsets.
template <class RowOf>
void chunked_rows(int n, std::vector<int32_t>& start, std::vector<int32_t>& out, RowOf&& row_of) {
  start.assign(static_cast<std::size_t>(n) + 1, 0);
  const int n_chunks = (n + kBuildChunk - 1) / kBuildChunk;
  std::vector<std::vector<int32_t>> parts(static_cast<std::size_t>(n_chunks));
#pragma omp parallel for schedule(dynamic) if (n >= kParallelMin)
  for (int c = 0; c < n_chunks; ++c) {
    std::vector<int32_t>& part = parts[static_cast<std::size_t>(c)];
    const int i_end = std::min(n, (c + 1) * kBuildChunk);
    for (int i = c * kBuildChunk; i < i_end; ++i) {
      const std::size_t before = part.size();
      row_of(i, part);
      start[i + 1] = static_cast<int32_t>(part.size() - before);
    }
  }
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  out.clear();
  out.reserve(total);
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
}

}  // namespace

void NeighbourList::build(const SphereArrays& spheres, const std::vector<Wall>& walls,
                          double max_radius) {
  ++n_rebuilds_;
  build_pairs(spheres, max_radius);
  build_wall_candidates(spheres, walls);
  pos_at_outer_build_ = spheres.position;
  pos_at_build_ = spheres.position;
}

void NeighbourList::refresh(const SphereArrays& spheres) {
  ++n_refreshes_;
  build_table(spheres);
  pos_at_build_ = spheres.position;
}

void NeighbourList::build_table(const SphereArrays& spheres) {
  const int n = spheres.size();
  const std::vector<Vec3>& pos = spheres.position;
  const std::vector<double>& rad = spheres.radius;
  const bool carry = pair_start_.size() == static_cast<std::size_t>(n) + 1;
  next_start_.assign(n + 1, 0);
  next_j_.clear();
  next_active_.clear();
  next_spring_.clear();
  for (int i = 0; i < n; ++i) {
    const Vec3 pi = pos[i];
    const double ri = rad[i];
    int a = carry ? pair_start_[i] : 0;
    const int a_end = carry ? pair_start_[i + 1] : 0;
    for (int k = outer_start_[i]; k < outer_start_[i + 1]; ++k) {
      const int j = outer_j_[k];
      const double cut = ri + rad[j] + inner_skin_;
      if (!(norm2(pos[j] - pi) < cut * cut)) continue;
      // Carry the spring and the touching flag of a pair that stays (both rows sorted by j).
      while (a < a_end && pair_j_[a] < j) ++a;
      const bool kept = a < a_end && pair_j_[a] == j;
      next_j_.push_back(j);
      next_spring_.push_back(kept ? pair_spring_[a] : Vec3{});
      next_active_.push_back(kept ? pair_active_[a] : 0);
    }
    next_start_[i + 1] = static_cast<int32_t>(next_j_.size());
  }
  pair_start_.swap(next_start_);
  pair_j_.swap(next_j_);
  pair_spring_.swap(next_spring_);
  pair_active_.swap(next_active_);
}

void NeighbourList::build_pairs(const SphereArrays& spheres, double max_radius) {
  const int n = spheres.size();
  const std::vector<Vec3>& pos = spheres.position;
  const std::vector<double>& rad = spheres.radius;
  const std::vector<int32_t>& body = spheres.body;
  // Cell edge >= largest diameter + skin: every listed pair lies in neighbouring cells.
  cells_.build(pos, 2.0 * max_radius + skin_);

  // Candidate pairs i < j of different bodies within r_i + r_j + skin, CSR by i, j ascending.
  // Rows in chunks over the threads (the cell list is read-only here), joined in order.
  std::vector<int32_t> new_start, new_j;
  chunked_rows(n, new_start, new_j, [&](int i, std::vector<int32_t>& out) {
    const std::size_t first = out.size();
    const Vec3 pi = pos[i];
    const double ri = rad[i];
    const int bi = body[i];
    cells_.for_each_near(i, [&](int j) {
      if (j <= i || body[j] == bi) return;
      const double cut = ri + rad[j] + skin_;
      if (norm2(pos[j] - pi) < cut * cut) out.push_back(j);
    });
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  });
  // The cell list is scratch: give its memory back until the next build.
  cells_.release();

  outer_start_ = std::move(new_start);
  outer_j_ = std::move(new_j);
  // The pair table from the new outer list, carrying the springs of pairs that stay; a
  // pair is flagged touching when it carries a spring (new ones start at zero).
  build_table(spheres);
  for (std::size_t k = 0; k < pair_spring_.size(); ++k)
    pair_active_[k] = norm2(pair_spring_[k]) > 0.0;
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
  std::vector<int32_t> start, ids;
  chunked_rows(n, start, ids, [&](int s, std::vector<int32_t>& out) {
    for (int w = 0; w < nw; ++w)
      if (wall_gap(wide[w], spheres.position[s], spheres.radius[s] + skin_).overlap > 0.0)
        out.push_back(w);
  });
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

ListUpdate NeighbourList::rebuild_kind(double max_sphere_d2, const std::vector<Wall>& walls,
                                       const SphereArrays& spheres) const {
  double wall_d2 = 0.0;
  for (std::size_t w = 0; w < walls.size() && w < wall_point_at_build_.size(); ++w)
    wall_d2 = std::max(wall_d2, norm2(walls[w].point - wall_point_at_build_[w]));
  if (wall_d2 > 0.25 * skin_ * skin_) return ListUpdate::kRebuild;
  if (!(max_sphere_d2 > 0.25 * inner_skin_ * inner_skin_)) return ListUpdate::kNone;
  // A refreshed table holds every pair within r_i + r_j + inner_skin only if no sphere
  // moved more than (skin - inner_skin)/2 since the outer build (two spheres closing in
  // by that much each use up the difference); nor then can one reach a wall it is not a
  // candidate of before the next refresh (it stays within skin/2).
  const double margin = 0.5 * (skin_ - inner_skin_);
  if (margin <= 0.0) return ListUpdate::kRebuild;
  const std::vector<Vec3>& pos = spheres.position;
  for (std::size_t s = 0; s < pos.size(); ++s)
    if (norm2(pos[s] - pos_at_outer_build_[s]) > margin * margin) return ListUpdate::kRebuild;
  return ListUpdate::kRefresh;
}

void NeighbourList::forget() {
  pos_at_build_.clear();
  pos_at_outer_build_.clear();
  outer_start_.clear();
  outer_j_.clear();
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
  return bytes(outer_start_) + bytes(outer_j_) + bytes(pos_at_outer_build_) + bytes(next_start_) +
         bytes(next_j_) + bytes(next_active_) + bytes(next_spring_) + bytes(pair_start_) +
         bytes(pair_j_) + bytes(pair_active_) + bytes(pair_spring_) + bytes(wall_start_) +
         bytes(wall_id_) + bytes(wall_spring_) + bytes(pos_at_build_) +
         bytes(wall_point_at_build_) + cells_.memory_bytes();
}

}  // namespace dem

#include "clump/sphere_fill.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>

#include "clump/surface_distance.hpp"
#include "clump/voxel_grid.hpp"

namespace clump {
namespace {

// Calls fn(linear index) for every voxel centre in the closed ball (c, r), row by row; with
// stride 2 only for those of the even sub-lattice (i, j, k all even).
template <class Fn>
void for_ball(const VoxelGrid& g, const Eigen::Vector3d& c, double r, Fn&& fn, int stride = 1) {
  const double h = g.h, r2 = r * r;
  auto align = [&](int a) { return stride == 1 ? a : a + (a & 1); };
  const int j0 = align(std::max(0, int(std::ceil((c.y() - r - g.origin.y()) / h))));
  const int j1 = std::min(g.ny - 1, int(std::floor((c.y() + r - g.origin.y()) / h)));
  const int k0 = align(std::max(0, int(std::ceil((c.z() - r - g.origin.z()) / h))));
  const int k1 = std::min(g.nz - 1, int(std::floor((c.z() + r - g.origin.z()) / h)));
  for (int k = k0; k <= k1; k += stride) {
    const double dz = g.origin.z() + h * k - c.z();
    for (int j = j0; j <= j1; j += stride) {
      const double dy = g.origin.y() + h * j - c.y();
      const double rem = r2 - dz * dz - dy * dy;
      if (rem < 0) continue;
      const double s = std::sqrt(rem);
      const int i0 = align(std::max(0, int(std::ceil((c.x() - s - g.origin.x()) / h))));
      const int i1 = std::min(g.nx - 1, int(std::floor((c.x() + s - g.origin.x()) / h)));
      std::size_t idx = g.index(i0, j, k);
      for (int i = i0; i <= i1; i += stride, idx += stride) fn(idx);
    }
  }
}

// 1D squared distance transform of samples f (Felzenszwalb & Huttenlocher 2012, alg. 1).
void edt_1d(const double* f, int n, std::ptrdiff_t stride, double* out, std::vector<int>& v,
            std::vector<double>& z, std::vector<double>& fv) {
  for (int q = 0; q < n; ++q) fv[q] = f[q * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -1e300;
  z[1] = 1e300;
  for (int q = 1; q < n; ++q) {
    double s =
        ((fv[q] + double(q) * q) - (fv[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (s <= z[k]) {
      --k;
      s = ((fv[q] + double(q) * q) - (fv[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = 1e300;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    out[q * stride] = double(q - v[k]) * (q - v[k]) + fv[v[k]];
  }
}

// Squared distance [voxels^2] from every voxel centre to the nearest outside centre.
std::vector<double> squared_edt(const VoxelGrid& g) {
  constexpr double kFar = 1e20;
  std::vector<double> D(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) D[i] = g.inside[i] ? kFar : 0.0;
  const int nmax = std::max({g.nx, g.ny, g.nz});
  std::vector<int> v(nmax + 1);
  std::vector<double> z(nmax + 2), fv(nmax + 1);
  const std::ptrdiff_t sx = 1, sy = g.nx, sz = std::ptrdiff_t(g.nx) * g.ny;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      edt_1d(&D[g.index(0, j, k)], g.nx, sx, &D[g.index(0, j, k)], v, z, fv);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      edt_1d(&D[g.index(i, 0, k)], g.ny, sy, &D[g.index(i, 0, k)], v, z, fv);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      edt_1d(&D[g.index(i, j, 0)], g.nz, sz, &D[g.index(i, j, 0)], v, z, fv);
  return D;
}

struct Cover {
  const VoxelGrid& g;
  std::vector<std::uint16_t> count;
  long in = 0, out = 0;
  explicit Cover(const VoxelGrid& grid) : g(grid), count(grid.size(), 0) {}
  void add(const Sphere& s, int sign) {
    for_ball(g, s.center, s.radius, [&](std::size_t v) {
      if (sign > 0) {
        if (count[v]++ == 0) (g.inside[v] ? in : out) += 1;
      } else {
        if (--count[v] == 0) (g.inside[v] ? in : out) -= 1;
      }
    });
  }
  long new_inside(const Sphere& s) const {
    long n = 0;
    for_ball(g, s.center, s.radius, [&](std::size_t v) { n += (g.inside[v] && count[v] == 0); });
    return n;
  }
  // new_inside estimated on the even sub-lattice (x 8) for spheres of more than 6 voxels,
  // where it is 8 times cheaper and within a few per cent.
  long new_inside_estimate(const Sphere& s) const {
    if (s.radius < 6 * g.h) return new_inside(s);
    long n = 0;
    for_ball(
        g, s.center, s.radius, [&](std::size_t v) { n += (g.inside[v] && count[v] == 0); }, 2);
    return 8 * n;
  }
  // Change of (covered inside, covered outside) if sphere a is replaced by b. Walks only the
  // symmetric difference of the two balls, row by row (at most two runs per row each way), so
  // a small move costs O(r^2 / h^2) rather than O(r^3 / h^3).
  void delta(const Sphere& a, const Sphere& b, long& d_in, long& d_out) const {
    d_in = d_out = 0;
    const double h = g.h;
    const Eigen::Vector3d lo =
        a.center.cwiseMin(b.center) - Eigen::Vector3d::Constant(std::max(a.radius, b.radius));
    const Eigen::Vector3d hi =
        a.center.cwiseMax(b.center) + Eigen::Vector3d::Constant(std::max(a.radius, b.radius));
    const int j0 = std::max(0, int(std::ceil((lo.y() - g.origin.y()) / h)));
    const int j1 = std::min(g.ny - 1, int(std::floor((hi.y() - g.origin.y()) / h)));
    const int k0 = std::max(0, int(std::ceil((lo.z() - g.origin.z()) / h)));
    const int k1 = std::min(g.nz - 1, int(std::floor((hi.z() - g.origin.z()) / h)));
    auto run = [&](const Sphere& s, double y, double z, int& i0, int& i1) {
      const double dy = y - s.center.y(), dz = z - s.center.z();
      const double rem = s.radius * s.radius - dy * dy - dz * dz;
      if (rem < 0) {
        i0 = 1, i1 = 0;
        return;
      }
      const double w = std::sqrt(rem);
      i0 = std::max(0, int(std::ceil((s.center.x() - w - g.origin.x()) / h)));
      i1 = std::min(g.nx - 1, int(std::floor((s.center.x() + w - g.origin.x()) / h)));
    };
    for (int k = k0; k <= k1; ++k) {
      const double z = g.origin.z() + h * k;
      for (int j = j0; j <= j1; ++j) {
        const double y = g.origin.y() + h * j;
        int a0, a1, b0, b1;
        run(a, y, z, a0, a1);
        run(b, y, z, b0, b1);
        const std::size_t row = g.index(0, j, k);
        // Voxels leaving: in a, not in b.
        auto leave = [&](int i0, int i1) {
          for (int i = i0; i <= i1; ++i)
            if (count[row + i] == 1) (g.inside[row + i] ? d_in : d_out) -= 1;
        };
        auto enter = [&](int i0, int i1) {
          for (int i = i0; i <= i1; ++i)
            if (count[row + i] == 0) (g.inside[row + i] ? d_in : d_out) += 1;
        };
        if (b0 > b1) {
          leave(a0, a1);
        } else if (a0 > a1) {
          enter(b0, b1);
        } else {
          leave(a0, std::min(a1, b0 - 1));
          leave(std::max(a0, b1 + 1), a1);
          enter(b0, std::min(b1, a0 - 1));
          enter(std::max(b0, a1 + 1), b1);
        }
      }
    }
  }
};

}  // namespace

void validate(const FillOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("sphere fill: " + what); };
  if (o.n_spheres < 1) bad("n_spheres = " + std::to_string(o.n_spheres) + "; must be >= 1");
  if (o.target_iou < 0 || o.target_iou >= 1)
    bad("target IoU = " + std::to_string(o.target_iou) + "; must be in (0, 1) (or 0 for none)");
  if (!(o.min_radius_ratio > 0 && o.min_radius_ratio <= 1))
    bad("min_radius_ratio = " + std::to_string(o.min_radius_ratio) + "; must be in (0, 1]");
  if (!(o.max_spill >= 0)) bad("max_spill must be >= 0");
  if (!(o.spill_weight >= 0)) bad("spill_weight must be >= 0");
  if (!(o.max_protrusion >= 0 && o.max_protrusion <= 2))
    bad("max_protrusion = " + std::to_string(o.max_protrusion) + " voxels; must be in [0, 2]");
  if (o.resolution != 0 && o.resolution < 16)
    bad("resolution = " + std::to_string(o.resolution) + "; must be >= 16 (or 0 for automatic)");
  if (o.refine_sweeps < 0) bad("refine_sweeps must be >= 0");
}

FillResult fill_spheres(const TriMesh& mesh, const FillOptions& o) {
  validate(o);
  using clock = std::chrono::steady_clock;
  auto t_start = clock::now();
  auto lap = [&] {
    const auto now = clock::now();
    const double s = std::chrono::duration<double>(now - t_start).count();
    t_start = now;
    return s;
  };
  FillResult res;
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = mesh.V.colwise().maxCoeff().transpose();
  // Automatic: 80 voxels along the longest side, but at least 20 across the thinnest (flat
  // particles), at most 200 along the longest.
  const double longest = (hi - lo).maxCoeff(), thinnest = (hi - lo).minCoeff();
  res.resolution = o.resolution > 0
                       ? o.resolution
                       : std::clamp(int(std::ceil(longest / (thinnest / 20))), 80, 200);
  const double h = longest / res.resolution;
  const double pad = 3 * h;  // room for the refinement's spill (at most max_protrusion <= 2 h)
  const VoxelGrid g = make_voxel_grid(mesh, lo - Eigen::Vector3d::Constant(pad),
                                      hi + Eigen::Vector3d::Constant(pad), h);
  const SurfaceDistance sd(mesh);
  // Distance field: exact Euclidean distance transform of the voxel centres to the nearest
  // outside centre (Felzenszwalb & Huttenlocher 2012), less h/2 for the surface lying between
  // the two. It only ranks and filters candidates; their radii come from the AABB tree.
  std::vector<double> d = squared_edt(g);
  long n_inside = 0;
  for (std::size_t v = 0; v < g.size(); ++v) {
    if (g.inside[v]) {
      ++n_inside;
      d[v] = std::max(0.0, (std::sqrt(d[v]) - 0.5) * h);
    } else {
      d[v] = 0;
    }
  }
  if (n_inside == 0)
    throw std::invalid_argument("sphere fill: no voxel centre lies inside the mesh at resolution " +
                                std::to_string(res.resolution));
  const double d_max = *std::max_element(d.begin(), d.end());
  res.seconds_distance = lap();
  // Candidates on the discrete medial axis.
  const double r_floor = o.min_radius_ratio * d_max;
  std::vector<Sphere> cand;
  auto collect = [&](double tol) {
    cand.clear();
    for (int k = 1; k + 1 < g.nz; ++k)
      for (int j = 1; j + 1 < g.ny; ++j)
        for (int i = 1; i + 1 < g.nx; ++i) {
          const std::size_t v = g.index(i, j, k);
          if (!g.inside[v] || d[v] < r_floor) continue;
          bool medial = true;
          for (int c = -1; c <= 1 && medial; ++c)
            for (int b = -1; b <= 1 && medial; ++b)
              for (int a = -1; a <= 1 && medial; ++a) {
                if (!a && !b && !c) continue;
                const std::size_t q = g.index(i + a, j + b, k + c);
                if (!g.inside[q]) continue;
                const double dist = h * std::sqrt(double(a * a + b * b + c * c));
                if (d[q] >= d[v] + dist - tol) medial = false;
              }
          if (medial) cand.push_back({g.point(i, j, k), d[v]});
        }
    // Exact inscribed radii (AABB tree) for the survivors only.
    for (Sphere& c : cand) c.radius = sd.distance(c.center);
    std::erase_if(cand, [&](const Sphere& c) { return c.radius < r_floor; });
  };
  collect(0.2 * h);
  if (cand.size() < std::size_t(4 * o.n_spheres)) collect(-1.0);  // all interior voxels
  res.n_candidates = static_cast<int>(cand.size());

  auto inside_at = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = (p - g.origin) / h;
    const int i = int(std::lround(q.x())), j = int(std::lround(q.y())), k = int(std::lround(q.z()));
    if (i < 0 || j < 0 || k < 0 || i >= g.nx || j >= g.ny || k >= g.nz) return false;
    return g.inside[g.index(i, j, k)] != 0;
  };
  // Off-grid polish of a chosen candidate: climb the distance field (gradient = direction
  // away from the closest surface point) in quarter-voxel steps while the inscribed radius
  // grows, so that the one sphere of a sphere mesh is its inscribed sphere, not a voxel's.
  auto polish = [&](Sphere s) {
    for (int it = 0; it < 16; ++it) {
      const Eigen::Vector3d away = s.center - sd.closest_point(s.center);
      const double n = away.norm();
      if (n == 0) break;
      const Eigen::Vector3d c = s.center + 0.25 * h * away / n;
      if (!inside_at(c)) break;
      const double r = sd.distance(c);
      if (r <= s.radius) break;
      s = {c, r};
    }
    return s;
  };

  // Lazy greedy maximum coverage (Minoux 1978).
  Cover cover(g);
  using Item = std::pair<long, int>;
  std::priority_queue<Item> pq;
  // Initial keys: an upper bound of each gain (voxel centres within r lie in cubes inside the
  // ball of radius r + sqrt(3)/2 h), so that only the candidates that come to the top are
  // ever counted exactly.
  for (int c = 0; c < static_cast<int>(cand.size()); ++c) {
    const double rb = cand[c].radius / h + 0.8661;
    pq.push({static_cast<long>(std::ceil(4.0 / 3.0 * 3.14159265358979 * rb * rb * rb)) + 1, c});
  }
  std::vector<Sphere>& S = res.spheres;
  auto iou = [&] { return double(cover.in) / double(n_inside + cover.out); };
  while (!pq.empty() && static_cast<int>(S.size()) < o.n_spheres) {
    if (o.target_iou > 0 && iou() >= o.target_iou) break;
    auto [stale, c] = pq.top();
    pq.pop();
    const long gain = cover.new_inside_estimate(cand[c]);
    if (gain <= 0) continue;
    if (!pq.empty() && gain < pq.top().first) {
      pq.push({gain, c});
      continue;
    }
    const Sphere p = polish(cand[c]);
    const Sphere& chosen = cover.new_inside_estimate(p) >= gain ? p : cand[c];
    S.push_back(chosen);
    cover.add(chosen, +1);
  }

  res.seconds_greedy = lap();
  if (o.refine && !S.empty()) {
    double r_max0 = 0;
    int i_max = 0;
    for (int s = 0; s < static_cast<int>(S.size()); ++s)
      if (S[s].radius > r_max0) r_max0 = S[s].radius, i_max = s;
    const double r_min = o.min_radius_ratio * r_max0;
    const long spill_cap = static_cast<long>(o.max_spill * n_inside);
    const double w = o.spill_weight;
    const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitZ()};
    for (int sweep = 0; sweep < o.refine_sweeps; ++sweep) {
      // Steps from 4 h down to h / 4: the coarse ones move whole spheres into corners and
      // ends the greedy left, the fine ones settle them.
      static constexpr double kSteps[] = {4, 2, 1, 1, 0.5, 0.5, 0.25, 0.25};
      const int idx = std::min(7, sweep * 8 / std::max(1, o.refine_sweeps));
      const double step = h * kSteps[idx];
      bool any = false;
      for (int s = 0; s < static_cast<int>(S.size()); ++s) {
        Sphere best = S[s];
        double best_gain = 0;
        long best_out = 0;
        auto consider = [&](const Sphere& t) {
          if (t.radius < r_min || (s == i_max && t.radius < r_max0)) return;
          if (!inside_at(t.center)) return;
          if (t.radius > sd.distance(t.center) + o.max_protrusion * h) return;
          long di, dout;
          cover.delta(S[s], t, di, dout);
          if (cover.out + dout > spill_cap && dout > 0) return;
          const double gain = double(di) - w * double(dout);
          if (gain > best_gain) best_gain = gain, best = t, best_out = dout;
        };
        for (int sign = -1; sign <= 1; sign += 2) {
          consider({S[s].center, S[s].radius + sign * step});
          for (const auto& a : axes) {
            consider({S[s].center + sign * step * a, S[s].radius});
            consider({S[s].center + sign * step * a, S[s].radius + step});
          }
        }
        (void)best_out;
        if (best_gain > 0) {
          cover.add(S[s], -1);
          S[s] = best;
          cover.add(S[s], +1);
          any = true;
        }
      }
      if (!any && step < 0.3 * h) break;
    }
  }
  // With an accuracy target: drop spheres the refined clump no longer needs, least useful
  // first, while the target still holds.
  if (o.target_iou > 0) {
    for (bool removed = true; removed && S.size() > 1;) {
      removed = false;
      int worst = -1;
      long worst_in = 0, worst_out = 0;
      for (int s = 0; s < static_cast<int>(S.size()); ++s) {
        long ui = 0, uo = 0;
        for_ball(g, S[s].center, S[s].radius, [&](std::size_t v) {
          if (cover.count[v] == 1) (g.inside[v] ? ui : uo) += 1;
        });
        if (worst < 0 || ui < worst_in) worst = s, worst_in = ui, worst_out = uo;
      }
      const double after = double(cover.in - worst_in) / double(n_inside + cover.out - worst_out);
      if (after >= o.target_iou) {
        cover.add(S[worst], -1);
        S.erase(S.begin() + worst);
        removed = true;
      }
    }
  }
  res.seconds_refine = lap();
  res.grid_iou = iou();
  res.grid_spill = double(cover.out) / n_inside;
  res.grid_uncovered = double(n_inside - cover.in) / n_inside;
  return res;
}

}  // namespace clump

// gangue_dem_bench: runs the reference benchmark of shared/bench/peers (BENCHMARK.md) with the
// gangue DEM core and prints its figures as key=value lines.
//
//   gangue_dem_bench b1 PARTICLES.txt [--steps 20000] [--threads N] [--rolling 0|1]
//   (every case also takes --kernel scalar|batch: the pair kernel, scalar by default)
//   gangue_dem_bench b2 SPHERES.txt   [--steps 5000]  [--threads N]
//   gangue_dem_bench scale PARTICLES.txt --spheres N [--steps 500] [--threads N]
//                          [--order morton|drums]
//
// B1: 10,000 spheres (id x y z r) settled in a 120 mm steel cylinder; B2: 10,000 rigid
// four-sphere clumps (clump_id sphere_id x y z r). Contact parameters of BENCHMARK.md section 1.
// scale: the size-scaling case. Copies of the settled B1 bed (b1s_particles.txt), each in its
// own 120 mm drum, stand side by side on one floor (drum axes 130 mm apart on a square grid)
// until the run holds at least N spheres: the same load-bearing bed (Z = 4.0) at any size, so
// throughput and bytes per sphere compare across sizes; not a periodic or a larger drum (a bed
// cut out of a drum loses its lateral support and relaxes: Z fell from 4.0 to 2.5 in 300 steps).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/system.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

struct Row {
  int id;
  int sub;
  dem::Vec3 x;
  double r;
};

std::vector<Row> read_rows(const std::string& path, bool clumps) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Row r{};
    if (clumps)
      s >> r.id >> r.sub >> r.x.x >> r.x.y >> r.x.z >> r.r;
    else
      s >> r.id >> r.x.x >> r.x.y >> r.x.z >> r.r;
    if (!s) throw std::runtime_error(path + ": bad line: " + line);
    rows.push_back(r);
  }
  return rows;
}

dem::MaterialTable benchmark_materials(double rolling) {
  dem::MaterialTable m;
  const int rock = m.add({"rock", 2700.0, 15e9, 0.0, 0.19});
  const int steel = m.add({"steel", 7850.0, 193e9, 0.0, 0.28});
  m.set_interaction(rock, rock, {0.16, 0.44, rolling});
  m.set_interaction(rock, steel, {0.23, 0.27, rolling});
  return m;
}

void add_drum(dem::System& sys) {
  dem::Wall floor;
  floor.name = "floor";
  floor.material = 1;
  sys.add_wall(floor);
  dem::Wall cyl;
  cyl.name = "drum";
  cyl.kind = dem::WallKind::kCylinder;
  cyl.material = 1;
  cyl.radius = 0.060;
  cyl.length = 0.0;  // infinite, as LIGGGHTS/LAMMPS zcylinder
  sys.add_wall(cyl);
}

/// The bed of the scaling case: ceil(n / 10,000) copies of the B1 bed, each in its own drum
/// (an inner cylinder wall: a sphere outside it does not see it), on one floor.
std::vector<Row> drum_array(const std::vector<Row>& b1, long n, dem::System& sys) {
  constexpr double pitch = 0.130;  // drum axis spacing [m]: 10 mm between 120 mm drums
  const long copies = (n + static_cast<long>(b1.size()) - 1) / static_cast<long>(b1.size());
  const long cols = static_cast<long>(std::ceil(std::sqrt(double(copies))));
  dem::Wall floor;
  floor.name = "floor";
  floor.material = 1;
  sys.add_wall(floor);
  std::vector<Row> bed;
  bed.reserve(static_cast<std::size_t>(copies) * b1.size());
  for (long c = 0; c < copies; ++c) {
    const dem::Vec3 o{double(c % cols) * pitch, double(c / cols) * pitch, 0};
    dem::Wall cyl;
    cyl.name = "drum" + std::to_string(c);
    cyl.kind = dem::WallKind::kCylinder;
    cyl.material = 1;
    cyl.point = o;
    cyl.radius = 0.060;
    sys.add_wall(cyl);
    for (const Row& r : b1) bed.push_back({r.id, 0, r.x + o, r.r});
  }
  return bed;
}

/// Spreads the low 21 bits of v to every third bit (Morton interleave).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

/// Order of items along a Morton (Z-order) curve over cells of `h` [m], so neighbours sit
/// close in memory at any bed size (a z-major order puts a sphere's upper neighbours a whole
/// layer of the bed away: ~45,000 spheres at 10^6).
std::vector<int> spatial_order(const std::vector<dem::Vec3>& p, double h) {
  dem::Vec3 lo{1e300, 1e300, 1e300};
  for (const dem::Vec3& x : p) lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
  std::vector<std::uint64_t> key(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto cell = [&](double v, double v0) { return static_cast<std::uint64_t>((v - v0) / h); };
    key[i] = spread_bits(cell(p[i].x, lo.x)) | spread_bits(cell(p[i].y, lo.y)) << 1 |
             spread_bits(cell(p[i].z, lo.z)) << 2;
  }
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 3) {
      std::cerr << "usage: gangue_dem_bench b1|b2 INPUT [--steps N] [--threads N] [--rolling 0|1] "
                   "[--kernel scalar|batch] [--inner-skin F]\n";
      return 2;
    }
    const std::string which = argv[1], input = argv[2];
    long steps = which == "b1" ? 20000 : which == "b2" ? 5000 : 500;
    long n_target = 0;
    dem::PairKernel kernel = dem::PairKernel::kScalar;
    int threads = 0;
    double rolling = 0.0;
    double inner_skin = dem::Settings{}.inner_skin_fraction;
    // scale only: "morton" (one curve over the whole floor, the benchmark's order) or "drums"
    // (each drum's spheres together, a curve inside each): a diagnostic that keeps the far
    // pairs of a 10^4 bed at any size while every array still outgrows the caches.
    std::string order = "morton";
    for (int a = 3; a + 1 < argc; a += 2) {
      const std::string k = argv[a];
      if (k == "--steps")
        steps = std::atol(argv[a + 1]);
      else if (k == "--threads")
        threads = std::atoi(argv[a + 1]);
      else if (k == "--kernel") {
        const std::string v = argv[a + 1];
        if (v != "scalar" && v != "batch")
          throw std::invalid_argument("--kernel " + v + ": scalar or batch");
        kernel = v == "batch" ? dem::PairKernel::kBatch : dem::PairKernel::kScalar;
      } else if (k == "--spheres")
        n_target = std::atol(argv[a + 1]);
      else if (k == "--inner-skin")
        inner_skin = std::atof(argv[a + 1]);
      else if (k == "--order") {
        order = argv[a + 1];
        if (order != "morton" && order != "drums")
          throw std::invalid_argument("--order " + order + ": morton or drums");
      } else if (k == "--rolling")
        rolling = std::atoi(argv[a + 1]) ? 0.05 : 0.0;
      else
        throw std::invalid_argument("unknown option " + k);
    }
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
    threads = omp_get_max_threads();
#else
    threads = 1;
#endif
    dem::Settings s;
    s.dt = 1.0e-6;
    s.skin = 1.0e-3;
    s.rolling = dem::RollingModel::kLiggghtsCdt;  // parity with LIGGGHTS `rolling_friction cdt`
    s.finite_check_interval = 1000;
    s.pair_kernel = kernel;
    s.inner_skin_fraction = inner_skin;
    if (which != "b1" && which != "b2" && which != "scale")
      throw std::invalid_argument("unknown case " + which + " (b1, b2 or scale)");
    if (which == "scale" && n_target <= 0)
      throw std::invalid_argument("scale needs --spheres N (N > 0)");
    dem::System sys(s, benchmark_materials(rolling));
    const bool clumps = which == "b2";
    std::vector<Row> rows = read_rows(input, clumps);
    const std::size_t per_drum = rows.size();  // scale: drum_array() lays copies one after another
    if (which == "scale")
      rows = drum_array(rows, n_target, sys);
    else
      add_drum(sys);
    if (!clumps) {
      std::vector<dem::Vec3> p;
      for (const Row& r : rows) p.push_back(r.x);
      std::vector<int> idx;
      if (which == "scale" && order == "drums") {
        for (std::size_t c0 = 0; c0 < p.size(); c0 += per_drum) {
          const std::vector<dem::Vec3> part(p.begin() + c0, p.begin() + c0 + per_drum);
          for (int i : spatial_order(part, 0.009)) idx.push_back(static_cast<int>(c0) + i);
        }
      } else {
        idx = spatial_order(p, 0.009);
      }
      for (int i : idx) sys.add_sphere(rows[i].r, 0, {rows[i].x, {}, {}, {}});
    } else {
      std::map<int, std::vector<Row>> by_clump;
      for (const Row& r : rows) by_clump[r.id].push_back(r);
      std::vector<std::vector<Row>> bodies;
      std::vector<dem::Vec3> centres;
      for (auto& [id, members] : by_clump) {
        dem::Vec3 c{};
        for (const Row& m : members) c += m.x;
        centres.push_back((1.0 / members.size()) * c);
        bodies.push_back(members);
      }
      for (int b : spatial_order(centres, 0.009)) {
        dem::BodyTemplate t;
        for (const Row& m : bodies[b]) {
          t.centers.push_back(m.x);
          t.radii.push_back(m.r);
        }
        // The peers' convention (LAMMPS rigid/small, YADE clumps): member masses summed.
        t.mass = dem::sphere_sum_mass_properties(t.centers, t.radii, 2700.0);
        t.has_mass_properties = true;
        t.mass_density = 2700.0;
        sys.add_clump(sys.add_template(t), 0, {{0, 0, 0}, {}, {}, {}});
      }
    }
    const auto t_setup = std::chrono::steady_clock::now();
    sys.initialize();
    const auto t0 = std::chrono::steady_clock::now();
    sys.step(static_cast<int>(steps));
    const auto t1 = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(t1 - t0).count();
    const double setup = std::chrono::duration<double>(t0 - t_setup).count();
    const dem::Energy e = sys.energy();
    double zsum = 0;
    for (const dem::Vec3& p : sys.body_position()) zsum += p.z;
    const int n = sys.n_bodies();
    std::printf("code=gangue\nbench=%s\nthreads=%d\nrolling=%g\nsteps=%ld\nbodies=%d\nspheres=%d\n",
                which.c_str(), threads, rolling, steps, n, sys.n_spheres());
    std::printf("kernel=%s\n", kernel == dem::PairKernel::kBatch
                                   ? (std::string("batch/") + dem::batch_kernel_target()).c_str()
                                   : "scalar");
    std::printf("wall_s=%.4f\nsetup_s=%.4f\nparticle_steps_per_s=%.6g\nsphere_steps_per_s=%.6g\n",
                wall, setup, n * double(steps) / wall, sys.n_spheres() * double(steps) / wall);
    std::printf("Z_pp=%.4f\nke_J=%.6g\nerot_J=%.6g\nzave_m=%.6f\nrebuilds=%ld\n",
                2.0 * sys.n_pair_contacts() / n, e.kinetic_translational, e.kinetic_rotational,
                zsum / n, sys.n_rebuilds());
    std::printf("inner_skin_fraction=%g\nlist_refreshes=%ld\ntable_pairs=%zu\nouter_pairs=%zu\n",
                inner_skin, sys.n_list_refreshes(), sys.n_listed_pairs(), sys.n_outer_pairs());
    // Where the stepping time went (wall time per phase, ms per 1000 steps).
    const dem::PhaseTimes& pt = sys.phase_times();
    const double per_k = 1e6 / double(steps);
    std::printf(
        "phase_rebuild_ms_per_kstep=%.2f\nphase_pairs_ms_per_kstep=%.2f\n"
        "phase_gather_ms_per_kstep=%.2f\nphase_integrate_ms_per_kstep=%.2f\n"
        "phase_other_ms_per_kstep=%.2f\n",
        pt.rebuild * per_k, pt.pairs * per_k, pt.gather * per_k, pt.integrate * per_k,
        pt.other * per_k);
    std::printf("memory_bytes_per_sphere=%.1f\npeak_rss_MiB=%.1f\n",
                double(sys.memory_bytes()) / sys.n_spheres(), peak_rss_mib());
    // How far apart in memory the two spheres of a touching pair are (|i - j| in sphere
    // order): the pair kernel's j-side reads and writes hit the cache only when j was touched
    // a few thousand rows before (at 10^6 removing them buys ~8 %: bench/README.md).
    if (which == "scale") {
      const std::vector<dem::ContactRecord> cs = sys.contacts();
      const long limits[] = {1024, 4096, 16384, 65536, 262144};
      long n_pairs = 0, far[5] = {};
      for (const dem::ContactRecord& c : cs) {
        if (c.wall >= 0) continue;
        ++n_pairs;
        const long d = std::labs(static_cast<long>(c.sphere_i) - c.sphere_j);
        for (int k = 0; k < 5; ++k) far[k] += d > limits[k];
      }
      for (int k = 0; k < 5; ++k)
        std::printf("pairs_index_distance_gt_%ld=%.4f\n", limits[k],
                    n_pairs ? double(far[k]) / n_pairs : 0.0);
    }
    return 0;
  } catch (const std::exception& ex) {
    std::cerr << "gangue_dem_bench: error: " << ex.what() << "\n";
    return 1;
  }
}

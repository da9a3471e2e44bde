// bench_clump_compare: our clumps beside CLUMP's (../shared/data/meshes/CLUMP_BASELINE.md) at
// equal sphere counts on the shared meshes, the targets on every real grain, and the
// build time of a 100-sphere template from a ~50,000-face mesh. Writes the markdown table
// docs/clump_comparison.md is made of.
//
//   ./build/bin/bench_clump_compare [--shared DIR] [--out FILE] [--quick]
//                                   [--resolution N] [--max-spill F] [--protrusion V]
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "clump/clump_template.hpp"
#include "clump/mass_properties.hpp"
#include "clump/mesh_io.hpp"
#include "clump/metrics.hpp"
#include "clump/sphere_fill.hpp"

namespace {

namespace fs = std::filesystem;
using namespace clump;

// One row of CLUMP_BASELINE.md (figures measured there by an independent script).
struct Baseline {
  std::string mesh_label, file, method;
  int n;
  double iou, spill, uncovered, hausdorff, mean_dev, inertia_mm, r_ratio;
};

const std::vector<Baseline> kBaseline = {
    {"CLUMP cube", "clump_ref_hexahedron.stl", "EU", 21, 0.844, 0.004, 0.153, 0.135, 0.028, 0.125,
     0.356},
    {"CLUMP cube", "clump_ref_hexahedron.stl", "FM", 599, 0.962, 0.005, 0.033, 0.033, 0.004, 0.001,
     0.101},
    {"CLUMP ellipsoid 2:1:1", "clump_ref_ellipsoid_2_1_1.stl", "Favier", 10, 0.977, 0.004, 0.019,
     0.011, 0.004, 0.018, 0.201},
    {"sediment_scan_1", "walberla_sediment_scan_1.obj", "EU", 20, 0.822, 0.012, 0.168, 0.146, 0.026,
     0.110, 0.384},
    {"sediment_scan_1", "walberla_sediment_scan_1.obj", "EU", 100, 0.891, 0.026, 0.086, 0.085,
     0.015, 0.041, 0.242},
    {"sediment_scan_1", "walberla_sediment_scan_1.obj", "EU-Extended", 100, 0.512, 0.009, 0.484,
     0.337, 0.031, 0.077, 0.570},
    {"sediment_scan_1", "walberla_sediment_scan_1.obj", "FM", 53, 0.877, 0.115, 0.022, 0.109, 0.018,
     0.095, 0.181},
    {"sediment_scan_0", "walberla_sediment_scan_0.obj", "EU", 10, 0.547, 0.003, 0.451, 0.366, 0.087,
     0.401, 0.750},
    {"sediment_scan_0", "walberla_sediment_scan_0.obj", "EU", 30, 0.750, 0.007, 0.245, 0.212, 0.036,
     0.182, 0.510},
    {"sediment_scan_0", "walberla_sediment_scan_0.obj", "EU", 100, 0.866, 0.013, 0.122, 0.106,
     0.016, 0.079, 0.358},
    {"sediment_scan_0", "walberla_sediment_scan_0.obj", "FM", 74, 0.712, 0.329, 0.054, 0.319, 0.033,
     0.124, 0.102},
    {"stone slab A0", "ibois_stone_slab_A0.ply", "EU", 30, 0.413, 0.004, 0.585, 0.425, 0.071, 0.402,
     0.964},
    {"stone slab A0", "ibois_stone_slab_A0.ply", "FM", 74, 0.625, 0.131, 0.293, 0.195, 0.026, 0.074,
     0.193},
};

const std::vector<std::string> kRealGrains = {
    "walberla_sediment_scan_0.obj", "walberla_sediment_scan_1.obj", "ibois_stone_low_res_0.ply",
    "ibois_stone_low_res_AAA.ply",  "ibois_stone_low_res_E34.ply",  "ibois_stone_slab_A0.ply",
    "multisphere_example_grain.stl"};

struct Ours {
  ClumpMetrics m;
  double seconds = 0;
};

std::string f3(double x) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << x;
  return o.str();
}
std::string pct(double x) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << 100 * x << "%";
  return o.str();
}

// Midpoint subdivision (each triangle into four): same surface, 4x the faces.
TriMesh subdivide(const TriMesh& m) {
  std::map<std::pair<int, int>, int> mid;
  std::vector<Eigen::RowVector3d> v;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) v.push_back(m.V.row(i));
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    v.push_back(0.5 * (v[a] + v[b]));
    return mid[key] = static_cast<int>(v.size()) - 1;
  };
  TriMesh out;
  out.F.resize(4 * m.F.rows(), 3);
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const int a = m.F(t, 0), b = m.F(t, 1), c = m.F(t, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.F.row(4 * t) << a, ab, ca;
    out.F.row(4 * t + 1) << b, bc, ab;
    out.F.row(4 * t + 2) << c, ca, bc;
    out.F.row(4 * t + 3) << ab, bc, ca;
  }
  out.V.resize(v.size(), 3);
  for (std::size_t i = 0; i < v.size(); ++i) out.V.row(i) = v[i];
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("GANGUE_SHARED_DIR");
  fs::path shared = env && *env ? fs::path(env) : fs::path(GANGUE_SHARED_DIR);
  fs::path out_file;
  bool quick = false;
  FillOptions base;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return std::string(argv[++i]);
    };
    if (a == "--shared")
      shared = next();
    else if (a == "--out")
      out_file = next();
    else if (a == "--quick")
      quick = true;
    else if (a == "--resolution")
      base.resolution = std::stoi(next());
    else if (a == "--max-spill")
      base.max_spill = std::stod(next());
    else if (a == "--protrusion")
      base.max_protrusion = std::stod(next());
    else if (a == "--weight")
      base.spill_weight = std::stod(next());
    else if (a == "--sweeps")
      base.refine_sweeps = std::stoi(next());
    else {
      std::cerr
          << "usage: bench_clump_compare [--shared DIR] [--out FILE] [--quick] [--resolution N] "
             "[--max-spill F] [--protrusion V] [--weight W] [--sweeps S]\n";
      return 2;
    }
  }
  // The particle factory's cost per template (a 30 x 20 x 12 mm particle, 20 spheres): it
  // makes one per shape class and size cell, so this should stay well under a second.
  for (clump::ShapeClass c :
       {clump::ShapeClass::kCone, clump::ShapeClass::kPrism, clump::ShapeClass::kEllipsoid,
        clump::ShapeClass::kSheet, clump::ShapeClass::kCylinder}) {
    const auto t0 = std::chrono::steady_clock::now();
    const clump::ClumpTemplate t = clump::make_parametric_template(c, 0.03, 0.02, 0.012, 20);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "parametric_" << core::to_string(c) << "_s=" << f3(s) << " (" << t.spheres.size()
              << " spheres, grid IoU " << f3(t.fill.grid_iou) << ")\n";
  }
  const fs::path dir = shared / "data" / "meshes";
  if (!fs::exists(dir)) {
    std::cerr << "bench_clump_compare: no " << dir << " (set --shared or GANGUE_SHARED_DIR)\n";
    return 1;
  }
  std::map<std::string, TriMesh> meshes;
  auto mesh = [&](const std::string& f) -> const TriMesh& {
    auto it = meshes.find(f);
    if (it == meshes.end()) it = meshes.emplace(f, load_mesh(dir / f)).first;
    return it->second;
  };
  std::map<std::pair<std::string, int>, Ours> cache;
  auto ours = [&](const std::string& f, int n) -> const Ours& {
    auto key = std::make_pair(f, n);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    FillOptions o = base;
    o.n_spheres = n;
    const auto t0 = std::chrono::steady_clock::now();
    const FillResult r = fill_spheres(mesh(f), o);
    Ours res;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.m = clump_metrics(mesh(f), r.spheres);
    std::cerr << f << " N=" << n << ": IoU " << f3(res.m.iou) << " spill " << pct(res.m.spill)
              << " H " << f3(res.m.hausdorff) << " inertia "
              << pct(res.m.inertia_error_mass_matched) << " in " << f3(res.seconds)
              << " s (distance " << f3(r.seconds_distance) << ", greedy " << f3(r.seconds_greedy)
              << ", refine " << f3(r.seconds_refine) << ")\n";
    return cache[key] = res;
  };

  std::ostringstream md;
  md << "Fill settings: resolution " << (base.resolution ? base.resolution : 80) << ", max spill "
     << base.max_spill << ", max protrusion " << base.max_protrusion << " voxel, spill weight "
     << base.spill_weight << ", min radius ratio " << base.min_radius_ratio << ". Metrics: "
     << "150 voxels along the longest side, 60 k mesh points, 40 k sphere points "
        "(CLUMP_BASELINE.md).\n\n";
  md << "### At CLUMP's sphere counts\n\n"
     << "| mesh | CLUMP method | N | IoU CLUMP / ours | spill CLUMP / ours | not covered CLUMP / "
        "ours | "
        "Hausdorff/d_eq CLUMP / ours | mean dev/d_eq CLUMP / ours | inertia err (mass-matched) "
        "CLUMP / ours | "
        "r_min/r_max CLUMP / ours | targets |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, double> fm_spill;
  for (const Baseline& b : kBaseline)
    if (b.method == "FM") fm_spill[b.file] = b.spill;
  for (const Baseline& b : kBaseline) {
    if (quick && b.n > 120) continue;
    const Ours& r = ours(b.file, b.n);
    std::string verdict;
    if (b.method == "EU") {
      verdict += r.m.iou >= b.iou + 0.03 ? "IoU ✓" : "IoU ✗";
      verdict += r.m.hausdorff <= 0.8 * b.hausdorff ? ", H ✓" : ", H ✗";
    }
    if (fm_spill.count(b.file)) {
      if (!verdict.empty()) verdict += ", ";
      verdict += r.m.spill <= fm_spill[b.file] ? "spill ≤ FM ✓" : "spill ≤ FM ✗";
    }
    md << "| " << b.mesh_label << " | " << b.method << " | " << b.n << " | " << f3(b.iou) << " / **"
       << f3(r.m.iou) << "** | " << pct(b.spill) << " / " << pct(r.m.spill) << " | "
       << pct(b.uncovered) << " / " << pct(r.m.uncovered) << " | " << f3(b.hausdorff) << " / "
       << f3(r.m.hausdorff) << " | " << f3(b.mean_dev) << " / " << f3(r.m.mean_dev_mesh_to_clump)
       << " | " << pct(b.inertia_mm) << " / " << pct(r.m.inertia_error_mass_matched) << " | "
       << f3(b.r_ratio) << " / " << f3(r.m.r_min / r.m.r_max) << " | " << verdict << " |\n";
  }
  md << "\n### The issue's targets on the real grains\n\n"
     << "Targets: N = 100: IoU ≥ 0.92, spill ≤ 1 %, Hausdorff/d_eq ≤ 0.07, mass-matched inertia "
        "error ≤ 3 %; "
        "N = 30: IoU ≥ 0.85; slab, N = 200: IoU ≥ 0.85.\n\n"
     << "| mesh | faces | N | IoU | spill | not covered | Hausdorff/d_eq | mean dev/d_eq | inertia "
        "err same ρ / "
        "mass-matched | r_min/r_max | sphericity mesh / clump | voxel err | fill s | targets |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& f : kRealGrains) {
    std::vector<int> counts = {30, 100};
    if (f == "ibois_stone_slab_A0.ply") counts.push_back(200);
    for (int n : counts) {
      if (quick && n == 200) continue;
      const Ours& r = ours(f, n);
      std::string v;
      if (n == 30) v = r.m.iou >= 0.85 ? "IoU ✓" : "IoU ✗";
      if (n == 200) v = r.m.iou >= 0.85 ? "IoU ✓" : "IoU ✗";
      if (n == 100) {
        v += r.m.iou >= 0.92 ? "IoU ✓" : "IoU ✗";
        v += r.m.spill <= 0.01 ? ", spill ✓" : ", spill ✗";
        v += r.m.hausdorff <= 0.07 ? ", H ✓" : ", H ✗";
        v += r.m.inertia_error_mass_matched <= 0.03 ? ", I ✓" : ", I ✗";
      }
      md << "| " << f << " | " << mesh(f).F.rows() << " | " << n << " | " << f3(r.m.iou) << " | "
         << pct(r.m.spill) << " | " << pct(r.m.uncovered) << " | " << f3(r.m.hausdorff) << " | "
         << f3(r.m.mean_dev_mesh_to_clump) << " | " << pct(r.m.inertia_error_same_density) << " / "
         << pct(r.m.inertia_error_mass_matched) << " | " << f3(r.m.r_min / r.m.r_max) << " | "
         << f3(r.m.sphericity_mesh) << " / " << f3(r.m.sphericity_clump) << " | "
         << f3(r.m.voxel_error) << " | " << f3(r.seconds) << " | " << v << " |\n";
    }
  }
  md << "\n### Build time of a 100-sphere template from a large mesh (one core)\n\n"
     << "| mesh | faces | fill (s) | of which distance field / greedy / refine (s) | IoU "
        "|\n|---|---|---|---|---|\n";
  for (const std::string& f :
       {std::string("ibois_stone_low_res_E34.ply"), std::string("multisphere_example_grain.stl")}) {
    const TriMesh big = subdivide(mesh(f));
    FillOptions o = base;
    o.n_spheres = 100;
    const auto t0 = std::chrono::steady_clock::now();
    const FillResult r = fill_spheres(big, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const ClumpMetrics m = clump_metrics(big, r.spheres);
    md << "| " << f << " subdivided ×4 | " << big.F.rows() << " | " << f3(s) << " | "
       << f3(r.seconds_distance) << " / " << f3(r.seconds_greedy) << " / " << f3(r.seconds_refine)
       << " | " << f3(m.iou) << " |\n";
    std::cerr << f << " x4 (" << big.F.rows() << " faces): " << f3(s) << " s\n";
  }
  std::cout << md.str();
  if (!out_file.empty()) {
    std::ofstream o(out_file);
    o << md.str();
  }
  return 0;
}

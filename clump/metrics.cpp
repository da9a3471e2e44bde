#include "clump/metrics.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "clump/mass_properties.hpp"
#include "clump/surface_distance.hpp"
#include "clump/voxel_grid.hpp"

namespace clump {
namespace {

struct VoxelPart {
  double v_mesh = 0, v_clump = 0, v_both = 0;
  Eigen::Vector3d principal = Eigen::Vector3d::Zero();  // clump, unit density, ascending
};

VoxelPart voxel_part(const TriMesh& mesh, const std::vector<Sphere>& S, int resolution) {
  Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose();
  Eigen::Vector3d hi = mesh.V.colwise().maxCoeff().transpose();
  const double h = (hi - lo).maxCoeff() / resolution;
  for (const Sphere& s : S) {
    lo = lo.cwiseMin(s.center - Eigen::Vector3d::Constant(s.radius));
    hi = hi.cwiseMax(s.center + Eigen::Vector3d::Constant(s.radius));
  }
  const VoxelGrid g = make_voxel_grid(mesh, lo - Eigen::Vector3d::Constant(h),
                                      hi + Eigen::Vector3d::Constant(h), h);
  std::vector<std::uint8_t> in_clump(g.size(), 0);
  for (const Sphere& s : S) {
    const double r2 = s.radius * s.radius;
    const int j0 = std::max(0, int(std::ceil((s.center.y() - s.radius - g.origin.y()) / h)));
    const int j1 =
        std::min(g.ny - 1, int(std::floor((s.center.y() + s.radius - g.origin.y()) / h)));
    const int k0 = std::max(0, int(std::ceil((s.center.z() - s.radius - g.origin.z()) / h)));
    const int k1 =
        std::min(g.nz - 1, int(std::floor((s.center.z() + s.radius - g.origin.z()) / h)));
    for (int k = k0; k <= k1; ++k) {
      const double dz = g.origin.z() + h * k - s.center.z();
      for (int j = j0; j <= j1; ++j) {
        const double dy = g.origin.y() + h * j - s.center.y();
        const double rem = r2 - dy * dy - dz * dz;
        if (rem < 0) continue;
        const double w = std::sqrt(rem);
        const int i0 = std::max(0, int(std::ceil((s.center.x() - w - g.origin.x()) / h)));
        const int i1 = std::min(g.nx - 1, int(std::floor((s.center.x() + w - g.origin.x()) / h)));
        for (int i = i0; i <= i1; ++i) in_clump[g.index(i, j, k)] = 1;
      }
    }
  }
  long nm = 0, nc = 0, nb = 0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
  const Eigen::Vector3d ref = 0.5 * (lo + hi);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t v = g.index(i, j, k);
        nm += g.inside[v];
        if (!in_clump[v]) continue;
        ++nc;
        nb += g.inside[v];
        const Eigen::Vector3d p = g.point(i, j, k) - ref;
        m1 += p;
        m2 += p * p.transpose();
      }
  VoxelPart out;
  const double dv = h * h * h;
  out.v_mesh = nm * dv;
  out.v_clump = nc * dv;
  out.v_both = nb * dv;
  if (nc > 0) {
    const double mass = nc * dv;
    const Eigen::Vector3d c = m1 / nc;
    Eigen::Matrix3d second = m2 * dv - mass * c * c.transpose();  // ∫ x x^T about the COM
    second += Eigen::Matrix3d::Identity() * mass * h * h / 12.0;  // each voxel's own spread
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity() * second.trace() - second;
    out.principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  }
  return out;
}

}  // namespace

ClumpMetrics clump_metrics(const TriMesh& mesh, const std::vector<Sphere>& S,
                           const MetricsOptions& o) {
  if (S.empty()) throw std::invalid_argument("clump metrics: the clump has no spheres");
  for (const Sphere& s : S)
    if (!(s.radius > 0)) throw std::invalid_argument("clump metrics: a sphere has radius <= 0");
  ClumpMetrics m;
  m.n_spheres = static_cast<int>(S.size());
  m.r_min = S[0].radius;
  m.r_max = S[0].radius;
  for (const Sphere& s : S)
    m.r_min = std::min(m.r_min, s.radius), m.r_max = std::max(m.r_max, s.radius);
  const MassProperties mp = mesh_mass_properties(mesh, 1.0);
  const double V = mp.volume;
  m.d_eq = equal_volume_diameter(V);
  m.resolution = o.resolution;

  auto volumes = [&](const VoxelPart& p, double out[4]) {
    out[0] = p.v_clump / p.v_mesh;
    out[1] = p.v_both / (p.v_mesh + p.v_clump - p.v_both);
    out[2] = (p.v_clump - p.v_both) / p.v_mesh;
    out[3] = (p.v_mesh - p.v_both) / p.v_mesh;
  };
  const VoxelPart vp = voxel_part(mesh, S, o.resolution);
  double f[4];
  volumes(vp, f);
  m.volume_ratio = f[0];
  m.iou = f[1];
  m.spill = f[2];
  m.uncovered = f[3];
  m.mesh_voxel_volume_error = std::abs(vp.v_mesh / V - 1.0);
  if (o.error_estimate) {
    double c[4];
    volumes(voxel_part(mesh, S, std::max(8, o.resolution / 2)), c);
    for (int i = 0; i < 4; ++i) m.voxel_error = std::max(m.voxel_error, std::abs(c[i] - f[i]));
  }
  // Inertia: exact polyhedral principal moments (unit density) vs the union's voxels.
  for (int i = 0; i < 3; ++i) {
    const double ref = mp.principal_moments[i];
    const double same = vp.principal[i];
    const double matched = vp.principal[i] * (V / vp.v_clump);
    m.inertia_error_same_density = std::max(m.inertia_error_same_density, std::abs(same / ref - 1));
    m.inertia_error_mass_matched =
        std::max(m.inertia_error_mass_matched, std::abs(matched / ref - 1));
  }

  // Surface deviations.
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> cum(mesh.F.rows());
  double area = 0;
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(t, 0)).transpose(),
                          b = mesh.V.row(mesh.F(t, 1)).transpose(),
                          c = mesh.V.row(mesh.F(t, 2)).transpose();
    area += 0.5 * (b - a).cross(c - a).norm();
    cum[t] = area;
  }
  m.sphericity_mesh = wadell_sphericity(V, area);
  auto union_sdf = [&](const Eigen::Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const Sphere& s : S) best = std::min(best, (p - s.center).norm() - s.radius);
    return best;
  };
  double sum = 0, mx = 0;
  for (int n = 0; n < o.n_mesh_samples; ++n) {
    const double u = U(rng) * area;
    const Eigen::Index t = std::min<Eigen::Index>(
        mesh.F.rows() - 1, std::lower_bound(cum.begin(), cum.end(), u) - cum.begin());
    double r1 = U(rng), r2 = U(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Eigen::Vector3d a = mesh.V.row(mesh.F(t, 0)).transpose(),
                          b = mesh.V.row(mesh.F(t, 1)).transpose(),
                          c = mesh.V.row(mesh.F(t, 2)).transpose();
    const Eigen::Vector3d p = a + r1 * (b - a) + r2 * (c - a);
    const double dev = std::abs(union_sdf(p));
    sum += dev;
    mx = std::max(mx, dev);
  }
  m.mean_dev_mesh_to_clump = sum / o.n_mesh_samples / m.d_eq;
  m.max_dev_mesh_to_clump = mx / m.d_eq;

  const SurfaceDistance sd(mesh);
  double sphere_area = 0;
  for (const Sphere& s : S) sphere_area += 4 * std::numbers::pi * s.radius * s.radius;
  std::normal_distribution<double> N01;
  double exposed_area = 0, csum = 0, cmax = 0;
  long n_exposed = 0;
  for (std::size_t q = 0; q < S.size(); ++q) {
    const Sphere& s = S[q];
    const double a = 4 * std::numbers::pi * s.radius * s.radius;
    const int n = std::max(16, int(std::lround(o.n_clump_samples * a / sphere_area)));
    int exposed = 0;
    for (int k = 0; k < n; ++k) {
      Eigen::Vector3d dir(N01(rng), N01(rng), N01(rng));
      dir.normalize();
      const Eigen::Vector3d p = s.center + s.radius * dir;
      bool covered = false;
      for (std::size_t o2 = 0; o2 < S.size() && !covered; ++o2)
        if (o2 != q && (p - S[o2].center).squaredNorm() < S[o2].radius * S[o2].radius)
          covered = true;
      if (covered) continue;
      ++exposed;
      const double dev = sd.distance(p);
      csum += dev;
      cmax = std::max(cmax, dev);
    }
    n_exposed += exposed;
    exposed_area += a * exposed / n;
  }
  m.mean_dev_clump_to_mesh = n_exposed ? csum / n_exposed / m.d_eq : 0.0;
  m.max_dev_clump_to_mesh = cmax / m.d_eq;
  m.hausdorff = std::max(m.max_dev_mesh_to_clump, m.max_dev_clump_to_mesh);
  m.sphericity_clump = exposed_area > 0 ? wadell_sphericity(vp.v_clump, exposed_area) : 0.0;
  return m;
}

}  // namespace clump

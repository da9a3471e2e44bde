#include "dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <utility>

#include "dem/contact_hertz_mindlin.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dem {
namespace {

/// Bodies per reduction block: wall forces are summed per block, then over blocks in order,
/// so the sum does not depend on how blocks are shared among threads.
constexpr int kBlock = 256;
/// Loops are scheduled dynamically in chunks of 256 items: contact work varies along the bed
/// (dense bottom, loose top) and a busy machine may stall one thread; which thread runs a
/// chunk never changes the results (each item writes only its own outputs).
/// Below this many items a loop runs serially: a parallel region costs microseconds, more
/// than the work of a few hundred bodies.
[[maybe_unused]] constexpr long kParallelMin = 512;  // unused without OpenMP

std::string vec_str(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

void check_state(const BodyState& s, const std::string& what) {
  if (!is_finite(s.position) || !is_finite(s.velocity) || !is_finite(s.angular_velocity))
    throw std::invalid_argument(what + ": non-finite position or velocity " +
                                vec_str(s.position));
}

}  // namespace

System::System(Settings settings, MaterialTable materials)
    : settings_(settings), materials_(std::move(materials)) {
  if (!is_finite(settings_.gravity)) throw std::invalid_argument("gravity is not finite");
  if (settings_.dt < 0.0 || !std::isfinite(settings_.dt))
    throw std::invalid_argument("dt = " + std::to_string(settings_.dt) + " s; must be >= 0");
  if (!(settings_.dt_fraction > 0.0 && settings_.dt_fraction <= 1.0))
    throw std::invalid_argument("dt_fraction = " + std::to_string(settings_.dt_fraction) +
                                "; expected a value in (0, 1]");
  if (settings_.skin < 0.0)
    throw std::invalid_argument("skin = " + std::to_string(settings_.skin) + " m; must be >= 0");
}

int System::add_template(const BodyTemplate& t) {
  if (t.centers.empty() || t.centers.size() != t.radii.size())
    throw std::invalid_argument("template '" + t.name + "': needs spheres (centres and radii)");
  for (std::size_t k = 0; k < t.radii.size(); ++k) {
    if (!(t.radii[k] > 0.0) || !std::isfinite(t.radii[k]))
      throw std::invalid_argument("template '" + t.name + "': sphere " + std::to_string(k) +
                                  " has radius " + std::to_string(t.radii[k]) +
                                  " m; radii must be > 0");
    if (!is_finite(t.centers[k]))
      throw std::invalid_argument("template '" + t.name + "': sphere " + std::to_string(k) +
                                  " has a non-finite centre");
  }
  BodyTemplate stored = t;
  if (t.has_mass_properties) {
    if (!(t.mass.mass > 0.0))
      throw std::invalid_argument("template '" + t.name + "': mass = " +
                                  std::to_string(t.mass.mass) + " kg; must be > 0");
  } else {
    // Unit density; scaled by the body's material density in add_clump().
    stored.mass = sphere_union_mass_properties(t.centers, t.radii, 1.0);
    stored.mass_density = 1.0;
  }
  templates_.push_back(std::move(stored));
  return static_cast<int>(templates_.size()) - 1;
}

int System::add_sphere(double radius, int material, const BodyState& s) {
  if (initialized_) throw std::logic_error("add_sphere after initialize()");
  const std::string what = "sphere " + std::to_string(body_pos_.size());
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument(what + ": radius = " + std::to_string(radius) +
                                " m; must be > 0");
  if (material < 0 || material >= materials_.size())
    throw std::invalid_argument(what + ": material index " + std::to_string(material) +
                                " is not defined");
  check_state(s, what);
  const double rho = materials_.material(material).density;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double inertia = 0.4 * m * radius * radius;
  const int b = n_bodies();
  body_pos_.push_back(s.position);
  body_vel_.push_back(s.velocity);
  body_omega_.push_back(s.angular_velocity);
  body_angmom_.push_back(inertia * s.angular_velocity);
  body_force_.push_back({});
  body_torque_.push_back({});
  body_quat_.push_back(normalized(s.orientation));
  body_mass_.push_back(m);
  body_inv_mass_.push_back(1.0 / m);
  body_inertia_.push_back({inertia, inertia, inertia});
  body_inv_inertia_.push_back({1.0 / inertia, 1.0 / inertia, 1.0 / inertia});
  body_first_.push_back(n_spheres());
  body_nsph_.push_back(1);
  body_template_.push_back(-1);
  sph_pos_.push_back(s.position);
  sph_offset_.push_back({});
  sph_radius_.push_back(radius);
  sph_body_.push_back(b);
  sph_mat_.push_back(material);
  sph_single_.push_back(1);
  return b;
}

int System::add_clump(int tmpl, int material, const BodyState& s) {
  if (initialized_) throw std::logic_error("add_clump after initialize()");
  const std::string what = "clump " + std::to_string(body_pos_.size());
  if (tmpl < 0 || tmpl >= n_templates())
    throw std::invalid_argument(what + ": template index " + std::to_string(tmpl) +
                                " is not defined");
  if (material < 0 || material >= materials_.size())
    throw std::invalid_argument(what + ": material index " + std::to_string(material) +
                                " is not defined");
  check_state(s, what);
  const BodyTemplate& t = templates_[tmpl];
  const double scale =
      t.mass_density > 0.0 ? materials_.material(material).density / t.mass_density : 1.0;
  const double m = t.mass.mass * scale;
  Mat3 inertia = t.mass.inertia;
  for (double& v : inertia) v *= scale;
  const Eigen3x3 e = symmetric_eigen(inertia);  // principal frame -> template frame
  if (!(e.values.x > 0.0))
    throw std::invalid_argument("template '" + t.name + "': inertia tensor is not positive");
  const Quat q_user = normalized(s.orientation);
  const Quat q = normalized(q_user * e.rotation);  // principal -> world
  const Vec3 com = s.position + rotate(q_user, t.mass.center_of_mass);
  const int b = n_bodies();
  body_pos_.push_back(com);
  body_vel_.push_back(s.velocity);
  body_omega_.push_back(s.angular_velocity);
  const Vec3 w_body = rotate_inverse(q, s.angular_velocity);
  body_angmom_.push_back(rotate(q, hadamard(e.values, w_body)));
  body_force_.push_back({});
  body_torque_.push_back({});
  body_quat_.push_back(q);
  body_mass_.push_back(m);
  body_inv_mass_.push_back(1.0 / m);
  body_inertia_.push_back(e.values);
  body_inv_inertia_.push_back({1.0 / e.values.x, 1.0 / e.values.y, 1.0 / e.values.z});
  body_first_.push_back(n_spheres());
  body_nsph_.push_back(static_cast<int32_t>(t.centers.size()));
  body_template_.push_back(tmpl);
  for (std::size_t k = 0; k < t.centers.size(); ++k) {
    const Vec3 offset = rotate_inverse(e.rotation, t.centers[k] - t.mass.center_of_mass);
    sph_offset_.push_back(offset);
    sph_pos_.push_back(com + rotate(q, offset));
    sph_radius_.push_back(t.radii[k]);
    sph_body_.push_back(b);
    sph_mat_.push_back(material);
    sph_single_.push_back(0);
  }
  return b;
}

int System::add_wall(const Wall& w) {
  if (initialized_) throw std::logic_error("add_wall after initialize()");
  validate(w);
  if (w.material < 0 || w.material >= materials_.size())
    throw std::invalid_argument("wall '" + w.name + "': material index " +
                                std::to_string(w.material) + " is not defined");
  walls_.push_back(w);
  return n_walls() - 1;
}

void System::set_body_velocity(int b, const Vec3& v, const Vec3& w) {
  body_vel_.at(b) = v;
  body_omega_[b] = w;
  const Vec3 w_body = rotate_inverse(body_quat_[b], w);
  body_angmom_[b] = rotate(body_quat_[b], hadamard(body_inertia_[b], w_body));
}

void System::initialize() {
  if (initialized_) throw std::logic_error("initialize() called twice");
  if (n_bodies() == 0) throw std::invalid_argument("the scenario has no particles");
  materials_.mix();
  // Every material pair that can meet needs its interaction.
  std::set<int> used(sph_mat_.begin(), sph_mat_.end());
  for (int a : used) {
    for (int b : used)
      if (!materials_.has_interaction(a, b))
        throw std::invalid_argument("no interaction defined for materials '" +
                                    materials_.material(a).name + "' and '" +
                                    materials_.material(b).name + "'");
    for (const Wall& w : walls_)
      if (!materials_.has_interaction(a, w.material))
        throw std::invalid_argument("no interaction defined for materials '" +
                                    materials_.material(a).name + "' and '" +
                                    materials_.material(w.material).name + "' (wall '" +
                                    w.name + "')");
  }
  // Time step from the Rayleigh time of the smallest sphere.
  rayleigh_min_ = 1e300;
  double r_sum = 0.0;
  max_radius_ = 0.0;
  for (int s = 0; s < n_spheres(); ++s) {
    const Material& m = materials_.material(sph_mat_[s]);
    rayleigh_min_ = std::min(rayleigh_min_, rayleigh_time(sph_radius_[s], m.density,
                                                          m.shear_modulus, m.poisson_ratio));
    r_sum += sph_radius_[s];
    max_radius_ = std::max(max_radius_, sph_radius_[s]);
  }
  if (settings_.dt > 0.0) {
    dt_ = settings_.dt;
    if (dt_ > rayleigh_min_) {
      std::ostringstream s;
      s << "dt = " << dt_ << " s exceeds the Rayleigh time of the smallest sphere ("
        << rayleigh_min_ << " s); the run would be unstable. Use dt <= "
        << 0.3 * rayleigh_min_ << " s or leave dt unset";
      throw std::invalid_argument(s.str());
    }
    if (dt_ > 0.3 * rayleigh_min_) {
      std::ostringstream s;
      s << "dt = " << dt_ << " s is " << dt_ / rayleigh_min_
        << " of the smallest Rayleigh time; 0.1-0.3 is the usual range";
      warnings_.push_back(s.str());
    }
  } else {
    dt_ = settings_.dt_fraction * rayleigh_min_;
  }
  skin_ = settings_.skin > 0.0 ? settings_.skin : 0.25 * r_sum / n_spheres();
  wall_force_.assign(walls_.size(), Vec3{});
  initialized_ = true;
  update_sphere_positions();
  build_neighbours();
  compute_pair_forces();
  gather_and_kick(false);
}

Vec3 System::omega_from_angmom(int b) const {
  const Quat& q = body_quat_[b];
  return rotate(q, hadamard(body_inv_inertia_[b], rotate_inverse(q, body_angmom_[b])));
}

double System::place_spheres(int b) {
  // Sphere centres follow the body pose; returns the largest squared displacement of the
  // body's spheres since the last neighbour build (0 before the first build).
  const int first = body_first_[b];
  const bool tracked = !sph_pos_at_build_.empty();
  double max_d2 = 0.0;
  if (body_template_[b] < 0) {
    sph_pos_[first] = body_pos_[b];
    if (tracked) max_d2 = norm2(sph_pos_[first] - sph_pos_at_build_[first]);
    return max_d2;
  }
  const Quat& q = body_quat_[b];
  for (int s = first; s < first + body_nsph_[b]; ++s) {
    sph_pos_[s] = body_pos_[b] + rotate(q, sph_offset_[s]);
    if (tracked) max_d2 = std::max(max_d2, norm2(sph_pos_[s] - sph_pos_at_build_[s]));
  }
  return max_d2;
}

void System::kick_drift() {
  const double dt = dt_, h = 0.5 * dt_;
  const int nb = n_bodies();
  double max_d2 = 0.0;
  // Half kick, drift, rotation and sphere placement in one pass over the bodies.
#pragma omp parallel for schedule(dynamic, 256) reduction(max : max_d2) if (nb >= kParallelMin)
  for (int b = 0; b < nb; ++b) {
    body_vel_[b] += (h * body_inv_mass_[b]) * body_force_[b];
    body_pos_[b] += dt * body_vel_[b];
    if (body_template_[b] < 0) {
      body_omega_[b] += (h * body_inv_inertia_[b].x) * body_torque_[b];
    } else {
      // Rigid rotation with the full inertia: the world angular momentum takes the torque
      // half-kick; the orientation advances by the midpoint angular velocity (implicit
      // midpoint, two fixed-point passes), which keeps |L| exactly and the kinetic energy to
      // O(dt^2) without drift for a free body.
      body_angmom_[b] += h * body_torque_[b];
      const Quat q0 = body_quat_[b];
      const Vec3& inv_i = body_inv_inertia_[b];
      const Vec3 L = body_angmom_[b];
      auto omega_at = [&](const Quat& q) {
        return rotate(q, hadamard(inv_i, rotate_inverse(q, L)));
      };
      Vec3 w_mid = omega_at(q0);
      for (int it = 0; it < 2; ++it) {
        const Quat q_mid = normalized(quat_from_rotation_vector(h * w_mid) * q0);
        w_mid = omega_at(q_mid);
      }
      const Quat q1 = normalized(quat_from_rotation_vector(dt * w_mid) * q0);
      body_quat_[b] = q1;
      body_omega_[b] = omega_at(q1);
    }
    max_d2 = std::max(max_d2, place_spheres(b));
  }
  for (Wall& w : walls_) w.point += dt * w.velocity;
  rebuild_if_needed(max_d2);
}

void System::update_sphere_positions() {
  const int nb = n_bodies();
  double max_d2 = 0.0;
#pragma omp parallel for schedule(dynamic, 256) reduction(max : max_d2) if (nb >= kParallelMin)
  for (int b = 0; b < nb; ++b) max_d2 = std::max(max_d2, place_spheres(b));
  rebuild_if_needed(max_d2);
}

void System::rebuild_if_needed(double max_sphere_d2) {
  if (sph_pos_at_build_.empty()) return;
  double wall_d2 = 0.0;
  for (std::size_t w = 0; w < walls_.size() && w < wall_point_at_build_.size(); ++w)
    wall_d2 = std::max(wall_d2, norm2(walls_[w].point - wall_point_at_build_[w]));
  if (std::max(max_sphere_d2, wall_d2) > 0.25 * skin_ * skin_) build_neighbours();
}

void System::build_neighbours() {
  ++n_rebuilds_;
  const int n = n_spheres();
  // Grid over the bounding box; cell edge >= largest diameter + skin.
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& p : sph_pos_) {
    if (!is_finite(p)) {
      std::ostringstream s;
      s << "non-finite sphere position at step " << step_ << " (t = " << time_ << " s)";
      throw SimulationError(s.str());
    }
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  double h = 2.0 * max_radius_ + skin_;
  auto cells_for = [&](double edge, int axis) {
    return std::max(1, static_cast<int>((hi[axis] - lo[axis]) / edge) + 1);
  };
  // A dilute cloud would need a huge grid: coarsen until cells <= 4 n + 64.
  while (static_cast<double>(cells_for(h, 0)) * cells_for(h, 1) * cells_for(h, 2) >
         4.0 * n + 64.0)
    h *= 1.25;
  const int nx = cells_for(h, 0), ny = cells_for(h, 1), nz = cells_for(h, 2);
  const double inv_h = 1.0 / h;
  const int n_cells = nx * ny * nz;
  sph_cell_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (int s = 0; s < n; ++s) {
    const int cx = std::min(nx - 1, static_cast<int>((sph_pos_[s].x - lo.x) * inv_h));
    const int cy = std::min(ny - 1, static_cast<int>((sph_pos_[s].y - lo.y) * inv_h));
    const int cz = std::min(nz - 1, static_cast<int>((sph_pos_[s].z - lo.z) * inv_h));
    sph_cell_[s] = (cz * ny + cy) * nx + cx;
    ++cell_start_[sph_cell_[s] + 1];
  }
  for (int c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_sorted_.resize(n);
  {
    std::vector<int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int s = 0; s < n; ++s) cell_sorted_[fill[sph_cell_[s]]++] = s;
  }

  // Candidate pairs i < j of different bodies within r_i + r_j + skin, CSR by i, j ascending.
  std::vector<int32_t> new_start(n + 1, 0);
  std::vector<int32_t> new_j;
  new_j.reserve(pair_j_.size() + n);
  std::vector<int32_t> row;
  for (int i = 0; i < n; ++i) {
    row.clear();
    const int c = sph_cell_[i];
    const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    const Vec3 pi = sph_pos_[i];
    const double ri = sph_radius_[i];
    const int bi = sph_body_[i];
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx;
          if (x < 0 || x >= nx) continue;
          const int cell = (z * ny + y) * nx + x;
          for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
            const int j = cell_sorted_[k];
            if (j <= i || sph_body_[j] == bi) continue;
            const double cut = ri + sph_radius_[j] + skin_;
            if (norm2(sph_pos_[j] - pi) < cut * cut) row.push_back(j);
          }
        }
      }
    }
    std::sort(row.begin(), row.end());
    new_j.insert(new_j.end(), row.begin(), row.end());
    new_start[i + 1] = static_cast<int32_t>(new_j.size());
  }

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

  // The i side of each pair is summed per row in the force kernel; the j side is gathered
  // per body through these references, in ascending pair order (a fixed order).
  const int nb = n_bodies();
  body_ref_start_.assign(nb + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++body_ref_start_[sph_body_[pair_j_[k]] + 1];
  for (int b = 0; b < nb; ++b) body_ref_start_[b + 1] += body_ref_start_[b];
  pair_slot_.resize(np);
  {
    std::vector<int32_t> fill(body_ref_start_.begin(), body_ref_start_.end() - 1);
    for (std::size_t k = 0; k < np; ++k) pair_slot_[k] = fill[sph_body_[pair_j_[k]]]++;
  }
  jside_force_.assign(np, Vec3{});
  jside_torque_.assign(np, Vec3{});
  row_force_.assign(n, Vec3{});
  row_torque_.assign(n, Vec3{});
  build_wall_candidates();
  sph_pos_at_build_ = sph_pos_;
  // The cell list is scratch: give its memory back until the next build.
  std::vector<int32_t>().swap(cell_start_);
  std::vector<int32_t>().swap(cell_sorted_);
  std::vector<int32_t>().swap(sph_cell_);
}

void System::build_wall_candidates() {
  const int n = n_spheres();
  // Walls widened by the skin, so that a sphere that may reach a wall before the next build
  // is a candidate (disk edges and cylinder ends included).
  std::vector<Wall> wide = walls_;
  for (Wall& w : wide) {
    if (w.kind == WallKind::kPlane) {
      if (w.radius > 0.0) w.radius += skin_;
    } else if (w.length > 0.0) {
      w.point -= skin_ * w.normal;
      w.length += 2.0 * skin_;
    }
  }
  std::vector<int32_t> start(n + 1, 0), ids;
  ids.reserve(wall_id_.size() + 16);
  for (int s = 0; s < n; ++s) {
    for (int w = 0; w < n_walls(); ++w)
      if (wall_gap(wide[w], sph_pos_[s], sph_radius_[s] + skin_).overlap > 0.0) ids.push_back(w);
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
  wall_contact_force_.assign(wall_id_.size(), Vec3{});
  wall_point_at_build_.clear();
  for (const Wall& w : walls_) wall_point_at_build_.push_back(w.point);
}

void System::compute_pair_forces() {
  const int n = n_spheres();
  const double dt = dt_;
  const bool liggghts_rolling = settings_.rolling == RollingModel::kLiggghtsCdt;
  // Raw pointers, marked non-aliasing, so the compiler keeps them in registers across the
  // stores of the loop instead of reloading every vector's data pointer.
  const int32_t* __restrict start = pair_start_.data();
  const int32_t* __restrict pj = pair_j_.data();
  uint8_t* __restrict active = pair_active_.data();
  Vec3* __restrict spring = pair_spring_.data();
  const int32_t* __restrict slot = pair_slot_.data();
  Vec3* __restrict jside_force = jside_force_.data();
  Vec3* __restrict jside_torque = jside_torque_.data();
  Vec3* __restrict row_force = row_force_.data();
  Vec3* __restrict row_torque = row_torque_.data();
  const Vec3* __restrict x = sph_pos_.data();
  const double* __restrict rad = sph_radius_.data();
  const int32_t* __restrict body = sph_body_.data();
  const int32_t* __restrict mat = sph_mat_.data();
  const Vec3* __restrict com = body_pos_.data();
  const Vec3* __restrict vel = body_vel_.data();
  const Vec3* __restrict omega = body_omega_.data();
  const double* __restrict mass = body_mass_.data();
  const uint8_t* __restrict single = sph_single_.data();
  const MaterialTable& materials = materials_;
  // Rows of the half list: each row's pairs are written only by the thread that owns i.
#pragma omp parallel for schedule(dynamic, 256) if (n >= kParallelMin)
  for (int i = 0; i < n; ++i) {
    const int k_end = start[i + 1];
    Vec3 row_f{}, row_t{};
    const Vec3 xi = x[i];
    const double ri = rad[i];
    const int bi = body[i];
    const int mat_i = mat[i];
    for (int k = start[i]; k < k_end; ++k) {
      const int j = pj[k];
      const Vec3 d = xi - x[j];
      const double rj = rad[j];
      const double sum = ri + rj;
      const double dist2 = norm2(d);
      if (dist2 >= sum * sum) {
        // Most list entries are near misses inside the skin: touch their data only when
        // the contact just ended.
        if (active[k]) {
          active[k] = 0;
          spring[k] = {};
          jside_force[slot[k]] = {};
          jside_torque[slot[k]] = {};
        }
        continue;
      }
      active[k] = 1;
      const double dist = std::sqrt(dist2);
      const Vec3 nrm = (1.0 / dist) * d;
      const double overlap = sum - dist;
      const int bj = body[j];
      const double arm_i = ri - 0.5 * overlap, arm_j = rj - 0.5 * overlap;
      const Vec3 wi = omega[bi], wj = omega[bj];
      const double mi = mass[bi], mj = mass[bj];
      const PairParams& p = materials.pair(mat_i, mat[j]);
      Vec3 v_rel, lever_i, lever_j;
      const bool spheres = single[i] & single[j];
      if (spheres) {
        // Both bodies are plain spheres: levers lie along the normal, lever_i = -arm_i n and
        // lever_j = arm_j n, so w x lever needs one cross product for both.
        v_rel = (vel[bi] - vel[bj]) - cross(arm_i * wi + arm_j * wj, nrm);
      } else {
        const Vec3 c = x[j] + arm_j * nrm;  // middle of the overlap
        lever_i = c - com[bi];
        lever_j = c - com[bj];
        v_rel = (vel[bi] + cross(wi, lever_i)) - (vel[bj] + cross(wj, lever_j));
      }
      const ContactKinematics kin{nrm, overlap, v_rel, ri * rj / sum, mi * mj / (mi + mj)};
      const ContactForce f = hertz_mindlin(kin, p, dt, spring[k]);
      Vec3 ti, tj;
      if (spheres) {
        const Vec3 nf = cross(nrm, f.force);  // lever_i x F = -arm_i n x F; lever_j x -F = -arm_j n x F
        ti = -arm_i * nf;
        tj = -arm_j * nf;
      } else {
        ti = cross(lever_i, f.force);
        tj = cross(lever_j, -f.force);
      }
      if (p.mu_r > 0.0) {
        if (liggghts_rolling) {
          const Vec3 roll = rolling_torque_cdt(p.mu_r, f.normal_force, kin.r_star, wi - wj);
          ti += roll;
          tj -= roll;
        } else {
          const double li = spheres ? arm_i : norm(lever_i), lj = spheres ? arm_j : norm(lever_j);
          ti += rolling_torque_cdt(p.mu_r, f.normal_force, li, wi);
          tj += rolling_torque_cdt(p.mu_r, f.normal_force, lj, wj);
        }
      }
      row_f += f.force;
      row_t += ti;
      // The j side goes to the slot its body reads in order; zero when not in contact.
      jside_force[slot[k]] = -f.force;
      jside_torque[slot[k]] = tj;
    }
    row_force[i] = row_f;
    row_torque[i] = row_t;
  }
}

void System::gather_and_kick(bool kick) {
  const int nb = n_bodies();
  const int nw = n_walls();
  const int n_blocks = (nb + kBlock - 1) / kBlock;
  std::vector<Vec3> block_wall(static_cast<std::size_t>(n_blocks) * nw, Vec3{});
  const double dt = dt_, h = 0.5 * dt_;
  const Vec3 g = settings_.gravity;
#pragma omp parallel for schedule(dynamic, 256) if (nb >= kParallelMin)
  for (int blk = 0; blk < n_blocks; ++blk) {
    const int b_end = std::min(nb, (blk + 1) * kBlock);
    for (int b = blk * kBlock; b < b_end; ++b) {
      Vec3 f = body_mass_[b] * g;
      Vec3 t{};
      for (int s = body_first_[b]; s < body_first_[b] + body_nsph_[b]; ++s) {
        f += row_force_[s];
        t += row_torque_[s];
      }
      for (int r = body_ref_start_[b]; r < body_ref_start_[b + 1]; ++r) {
        f += jside_force_[r];
        t += jside_torque_[r];
      }
      const Vec3 com = body_pos_[b], v = body_vel_[b], w = body_omega_[b];
      const double m = body_mass_[b];
      for (int s = body_first_[b]; s < body_first_[b] + body_nsph_[b]; ++s) {
        const Vec3 x = sph_pos_[s];
        const double r = sph_radius_[s];
        for (int slot = wall_start_[s]; slot < wall_start_[s + 1]; ++slot) {
          const int wi = wall_id_[slot];
          const Wall& wall = walls_[wi];
          const WallGap gap = wall_gap(wall, x, r);
          if (gap.overlap <= 0.0) {
            wall_spring_[slot] = {};
            wall_contact_force_[slot] = {};
            continue;
          }
          const Vec3 c = x - (r - 0.5 * gap.overlap) * gap.normal;
          const Vec3 lever = c - com;
          const Vec3 v_rel = v + cross(w, lever) - wall.velocity;
          const ContactKinematics kin{gap.normal, gap.overlap, v_rel, r, m};
          const PairParams& p = materials_.pair(sph_mat_[s], wall.material);
          const ContactForce cf = hertz_mindlin(kin, p, dt, wall_spring_[slot]);
          wall_contact_force_[slot] = cf.force;
          f += cf.force;
          t += cross(lever, cf.force);
          if (p.mu_r > 0.0) {
            const double arm = settings_.rolling == RollingModel::kLiggghtsCdt ? r : norm(lever);
            t += rolling_torque_cdt(p.mu_r, cf.normal_force, arm, w);
          }
          block_wall[static_cast<std::size_t>(blk) * nw + wi] -= cf.force;
        }
      }
      body_force_[b] = f;
      body_torque_[b] = t;
      if (!kick) continue;
      body_vel_[b] += (h * body_inv_mass_[b]) * f;
      if (body_template_[b] < 0) {
        body_omega_[b] += (h * body_inv_inertia_[b].x) * t;
      } else {
        body_angmom_[b] += h * t;
        body_omega_[b] = omega_from_angmom(b);
      }
    }
  }
  for (int wi = 0; wi < nw; ++wi) {
    Vec3 sum{};
    for (int blk = 0; blk < n_blocks; ++blk) sum += block_wall[static_cast<std::size_t>(blk) * nw + wi];
    wall_force_[wi] = sum;
  }
}

void System::check_finite() const {
  for (int b = 0; b < n_bodies(); ++b)
    if (!is_finite(body_pos_[b]) || !is_finite(body_vel_[b]) || !is_finite(body_omega_[b])) {
      std::ostringstream s;
      s << "body " << b << " has a non-finite state at step " << step_ << " (t = " << time_
        << " s): position " << vec_str(body_pos_[b]) << ", velocity " << vec_str(body_vel_[b])
        << "; the time step (" << dt_ << " s) may be too large for the contact stiffness";
      throw SimulationError(s.str());
    }
}

void System::step(int n) {
  if (!initialized_) throw std::logic_error("step() before initialize()");
  for (int s = 0; s < n; ++s) {
    kick_drift();
    compute_pair_forces();
    gather_and_kick(true);
    ++step_;
    time_ += dt_;
    if (settings_.finite_check_interval > 0 && step_ % settings_.finite_check_interval == 0)
      check_finite();
  }
}

std::vector<ContactRecord> System::contacts() const {
  std::vector<ContactRecord> out;
  for (int i = 0; i < n_spheres(); ++i)
    for (int k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
    const int j = pair_j_[k];
    const Vec3 d = sph_pos_[i] - sph_pos_[j];
    const double sum = sph_radius_[i] + sph_radius_[j];
    const double dist = norm(d);
    if (dist >= sum) continue;
    ContactRecord c;
    c.body_i = sph_body_[i];
    c.body_j = sph_body_[j];
    c.sphere_i = i;
    c.sphere_j = j;
    c.normal = (1.0 / dist) * d;
    c.overlap = sum - dist;
    c.point = sph_pos_[j] + (sph_radius_[j] - 0.5 * c.overlap) * c.normal;
    c.force = -jside_force_[pair_slot_[k]];
    c.normal_force = dot(c.force, c.normal);
    c.tangential_force = norm(c.force - c.normal_force * c.normal);
    out.push_back(c);
    }
  for (int s = 0; s < n_spheres(); ++s)
    for (int slot = wall_start_[s]; slot < wall_start_[s + 1]; ++slot) {
      const int w = wall_id_[slot];
      const WallGap gap = wall_gap(walls_[w], sph_pos_[s], sph_radius_[s]);
      if (gap.overlap <= 0.0) continue;
      ContactRecord c;
      c.body_i = sph_body_[s];
      c.wall = w;
      c.sphere_i = s;
      c.normal = gap.normal;
      c.overlap = gap.overlap;
      c.point = sph_pos_[s] - (sph_radius_[s] - 0.5 * gap.overlap) * gap.normal;
      c.force = wall_contact_force_[slot];
      c.normal_force = dot(c.force, c.normal);
      c.tangential_force = norm(c.force - c.normal_force * c.normal);
      out.push_back(c);
    }
  return out;
}

long System::n_pair_contacts() const {
  long n = 0;
  for (int i = 0; i < n_spheres(); ++i)
    for (int k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const int j = pair_j_[k];
      const double sum = sph_radius_[i] + sph_radius_[j];
      if (norm2(sph_pos_[i] - sph_pos_[j]) < sum * sum) ++n;
    }
  return n;
}

Energy System::energy() const {
  Energy e;
  for (int b = 0; b < n_bodies(); ++b) {
    e.kinetic_translational += 0.5 * body_mass_[b] * norm2(body_vel_[b]);
    const Vec3 wb = rotate_inverse(body_quat_[b], body_omega_[b]);
    e.kinetic_rotational += 0.5 * dot(wb, hadamard(body_inertia_[b], wb));
    e.potential -= body_mass_[b] * dot(settings_.gravity, body_pos_[b]);
  }
  for (int i = 0; i < n_spheres(); ++i)
    for (int k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const int j = pair_j_[k];
      const double sum = sph_radius_[i] + sph_radius_[j];
      const double dist = norm(sph_pos_[i] - sph_pos_[j]);
      if (dist >= sum) continue;
      const PairParams& p = materials_.pair(sph_mat_[i], sph_mat_[j]);
      const double r_star = sph_radius_[i] * sph_radius_[j] / sum;
      const double overlap = sum - dist;
      e.elastic += hertz_normal_energy(overlap, r_star, p.e_star);
      e.elastic += 0.5 * 8.0 * p.g_star * std::sqrt(r_star * overlap) * norm2(pair_spring_[k]);
    }
  for (int s = 0; s < n_spheres(); ++s)
    for (int slot = wall_start_[s]; slot < wall_start_[s + 1]; ++slot) {
      const Wall& w = walls_[wall_id_[slot]];
      const WallGap gap = wall_gap(w, sph_pos_[s], sph_radius_[s]);
      if (gap.overlap <= 0.0) continue;
      const PairParams& p = materials_.pair(sph_mat_[s], w.material);
      e.elastic += hertz_normal_energy(gap.overlap, sph_radius_[s], p.e_star);
      e.elastic += 0.5 * 8.0 * p.g_star * std::sqrt(sph_radius_[s] * gap.overlap) *
                   norm2(wall_spring_[slot]);
    }
  return e;
}

std::size_t System::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t total = 0;
  total += bytes(body_pos_) + bytes(body_vel_) + bytes(body_omega_) + bytes(body_angmom_) +
           bytes(body_force_) + bytes(body_torque_) + bytes(body_quat_) + bytes(body_mass_) +
           bytes(body_inv_mass_) + bytes(body_inertia_) + bytes(body_inv_inertia_) +
           bytes(body_first_) + bytes(body_nsph_) + bytes(body_template_);
  total += bytes(sph_pos_) + bytes(sph_offset_) + bytes(sph_pos_at_build_) + bytes(sph_radius_) +
           bytes(sph_body_) + bytes(sph_mat_) + bytes(sph_single_) + bytes(sph_cell_) + bytes(cell_sorted_) +
           bytes(cell_start_);
  total += bytes(pair_start_) + bytes(pair_j_) + bytes(pair_active_) + bytes(pair_spring_) +
           bytes(jside_force_) + bytes(jside_torque_) + bytes(pair_slot_) + bytes(row_force_) +
           bytes(row_torque_) + bytes(body_ref_start_);
  total += bytes(wall_start_) + bytes(wall_id_) + bytes(wall_spring_) + bytes(wall_contact_force_) +
           bytes(wall_point_at_build_);
  return total;
}

System::RawState System::raw_state() const {
  RawState s;
  s.time = time_;
  s.step = step_;
  s.pos = body_pos_;
  s.vel = body_vel_;
  s.omega = body_omega_;
  s.angmom = body_angmom_;
  s.force = body_force_;
  s.torque = body_torque_;
  s.quat = body_quat_;
  for (const Wall& w : walls_) s.wall_points.push_back(w.point);
  s.pair_i.reserve(pair_j_.size());
  for (int i = 0; i < n_spheres(); ++i)
    for (int k = pair_start_[i]; k < pair_start_[i + 1]; ++k) s.pair_i.push_back(i);
  s.pair_j = pair_j_;
  s.pair_spring = pair_spring_;
  for (int sp = 0; sp < n_spheres(); ++sp)
    for (int slot = wall_start_[sp]; slot < wall_start_[sp + 1]; ++slot) {
      s.wall_sphere.push_back(sp);
      s.wall_index.push_back(wall_id_[slot]);
    }
  s.wall_spring = wall_spring_;
  return s;
}

void System::restore(const RawState& s) {
  if (!initialized_) throw std::logic_error("restore() before initialize()");
  const std::size_t nb = body_pos_.size();
  if (s.pos.size() != nb || s.vel.size() != nb || s.quat.size() != nb ||
      s.wall_points.size() != walls_.size() || s.wall_spring.size() != s.wall_sphere.size() ||
      s.wall_index.size() != s.wall_sphere.size() ||
      s.pair_i.size() != s.pair_j.size() || s.pair_i.size() != s.pair_spring.size())
    throw std::invalid_argument("checkpoint does not match this system (body or wall count)");
  time_ = s.time;
  step_ = s.step;
  body_pos_ = s.pos;
  body_vel_ = s.vel;
  body_omega_ = s.omega;
  body_angmom_ = s.angmom;
  body_force_ = s.force;
  body_torque_ = s.torque;
  body_quat_ = s.quat;
  for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].point = s.wall_points[w];
  // Rebuild the pair table at the restored positions, then put the saved springs back by pair.
  sph_pos_at_build_.clear();
  update_sphere_positions();
  pair_start_.clear();
  wall_start_.clear();
  build_neighbours();
  // Saved wall springs back by (sphere, wall); both lists are sorted by sphere then wall.
  {
    std::size_t a = 0;
    for (int sp = 0; sp < n_spheres(); ++sp)
      for (int slot = wall_start_[sp]; slot < wall_start_[sp + 1]; ++slot) {
        while (a < s.wall_sphere.size() &&
               (s.wall_sphere[a] < sp || (s.wall_sphere[a] == sp && s.wall_index[a] < wall_id_[slot])))
          ++a;
        if (a < s.wall_sphere.size() && s.wall_sphere[a] == sp && s.wall_index[a] == wall_id_[slot])
          wall_spring_[slot] = s.wall_spring[a];
      }
  }
  const int n = n_spheres();
  std::vector<int32_t> saved_start(n + 1, 0);
  for (std::size_t k = 0; k < s.pair_i.size(); ++k) ++saved_start[s.pair_i[k] + 1];
  for (int i = 0; i < n; ++i) saved_start[i + 1] += saved_start[i];
  for (int i = 0; i < n; ++i) {
    int a = saved_start[i];
    for (int k = pair_start_[i]; k < pair_start_[i + 1] && a < saved_start[i + 1]; ++k) {
      while (a < saved_start[i + 1] && s.pair_j[a] < pair_j_[k]) ++a;
      if (a < saved_start[i + 1] && s.pair_j[a] == pair_j_[k]) pair_spring_[k] = s.pair_spring[a];
    }
  }
}

}  // namespace dem

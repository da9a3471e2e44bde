#include "pipelines/repose/repose.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipelines/common/progress.hpp"
#include "pipelines/compress/compression.hpp"
#include "pipelines/compress/deposition.hpp"

namespace pipelines {
namespace {

using Clock = SteadyClock;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace

HeapAngle measure_heap(const std::vector<dem::Vec3>& centres, const std::vector<double>& radii,
                       double z_base, const AngleSpec& spec, double bin_width) {
  HeapAngle h;
  h.z_base = z_base;
  h.bin_width = bin_width;
  double top = z_base;
  for (std::size_t s = 0; s < centres.size(); ++s) {
    top = std::max(top, centres[s].z + radii[s]);
    h.outermost = std::max(h.outermost, std::hypot(centres[s].x, centres[s].y));
  }
  h.height = top - z_base;
  h.z_low = z_base + spec.flank_low * h.height;
  h.z_high = z_base + spec.flank_high * h.height;
  h.profiles = surface_profiles(centres, radii, {0, 0, 0}, spec.sectors, bin_width);
  std::vector<double> angles, feet;
  for (const SectorProfile& p : h.profiles) {
    h.fits.push_back(fit_flank(p.points, h.z_low, h.z_high));
    h.foot.push_back(h.fits.back() ? foot_radius(*h.fits.back(), z_base) : std::nullopt);
    if (h.fits.back()) angles.push_back(h.fits.back()->angle * kRadToDeg);
    if (h.foot.back()) feet.push_back(*h.foot.back());
  }
  h.angle_deg = mean_std(angles);
  h.radius = mean_std(feet);
  return h;
}

std::vector<dem::Vec3> plate_centres(double d, double plate_diameter) {
  std::vector<dem::Vec3> c;
  const double s = 1.001 * d, row = s * std::sqrt(3.0) / 2, R = 0.5 * plate_diameter - 0.5 * d;
  const int n = static_cast<int>(R / row) + 1;
  for (int j = -n; j <= n; ++j) {
    const double y = j * row, shift = (j % 2 != 0) ? 0.5 * s : 0.0;
    const int m = static_cast<int>(R / s) + 2;
    for (int i = -m; i <= m; ++i) {
      const double x = i * s + shift;
      if (std::hypot(x, y) <= R) c.push_back({x, y, 0.5 * d});
    }
  }
  return c;
}

ReposeRun run_repose(const ReposeSpec& spec, std::uint64_t seed,
                     const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  ReposeRun run;
  const double R = 0.5 * spec.cylinder.diameter;

  // --- particles, plate and placement ---------------------------------------------------
  run.particles = make_particles(spec.factory, seed);
  const ParticleSet& ps = run.particles;
  double r_min = 1e300, size_sum = 0;
  for (const dem::BodyTemplate& t : ps.templates)
    for (double r : t.radii) r_min = std::min(r_min, r);
  for (const Particle& p : ps.particles) size_sum += p.size;
  const double mean_size = size_sum / ps.particles.size();
  run.plate_sphere_diameter =
      spec.plate.sphere_diameter > 0 ? spec.plate.sphere_diameter : 2 * r_min;
  run.plate_diameter = spec.plate.diameter > 0 ? spec.plate.diameter : 3 * spec.cylinder.diameter;
  const double z_base = run.plate_sphere_diameter;
  const double solid_height = ps.volume / (std::numbers::pi * R * R);
  const double fill_height = spec.deposition.fill_height > 0
                                 ? spec.deposition.fill_height
                                 : std::max(spec.cylinder.height, 4.0 * solid_height);
  const std::vector<dem::Vec3> plate = plate_centres(run.plate_sphere_diameter, run.plate_diameter);
  run.n_plate_spheres = static_cast<int>(plate.size());
  say(fmt("factory: %.0f particles, %.0f spheres, %.4f kg; plate of %.0f fixed spheres",
          double(ps.particles.size()), double(ps.n_spheres), ps.mass, double(plate.size())));
  const std::vector<Placement> place = place_particles(ps, R, fill_height, seed + 1);

  // --- the system: floor, cylinder (extended upward to the fill height), plate ----------
  dem::System sys(spec.settings, spec.materials);
  dem::Wall floor;
  floor.name = "floor";
  floor.material = spec.plate.material;
  floor.point = {0, 0, 0};
  floor.normal = {0, 0, 1};
  sys.add_wall(floor);
  dem::Wall cyl;
  cyl.name = "cylinder";
  cyl.kind = dem::WallKind::kCylinder;
  cyl.material = spec.cylinder.material;
  cyl.point = {0, 0, 0};
  cyl.normal = {0, 0, 1};
  cyl.radius = R;
  cyl.length = std::max(spec.cylinder.height, z_base + fill_height) + 0.01;
  const int cyl_wall = sys.add_wall(cyl);
  for (std::size_t i = 0; i < ps.particles.size(); ++i) {
    const int t = sys.add_template(ps.templates[ps.particles[i].tmpl]);
    dem::BodyState st;
    st.position = place[i].position + dem::Vec3{0, 0, z_base};
    st.orientation = place[i].orientation;
    st.velocity = {0, 0, -spec.deposition.initial_speed};
    sys.add_clump(t, spec.particle_material, st);
  }
  const int n_bodies = static_cast<int>(ps.particles.size());
  for (const dem::Vec3& c : plate) {
    dem::BodyState st;
    st.position = c;
    sys.fix_body(sys.add_sphere(0.5 * run.plate_sphere_diameter, spec.plate.material, st));
  }
  sys.initialize();
  run.dt = sys.dt();
  run.rayleigh_time = sys.rayleigh_time_min();
  say(fmt("system: dt = %.3g s (%.2f x the smallest Rayleigh time)", sys.dt(),
          sys.dt() / sys.rayleigh_time_min()));

  // The particles' spheres (the plate's come after them).
  std::vector<int> mine;
  for (int s = 0; s < sys.n_spheres(); ++s)
    if (sys.sphere_body()[s] < n_bodies) mine.push_back(s);
  auto highest_top = [&] {
    double top = 0;
    for (int s : mine) top = std::max(top, sys.sphere_position()[s].z + sys.sphere_radius()[s]);
    return top;
  };

  // --- 1. filling: deposition in the cylinder ------------------------------------------
  auto t0 = Clock::now();
  double v = deposit_until_settled(sys, spec.deposition, ps.mass, "filling", say);
  run.fill_end = sys.time();
  run.fill_wall_seconds = seconds_since(t0);
  run.fill_top = highest_top();
  {
    std::vector<dem::Vec3> pos;
    std::vector<double> rad;
    for (int s : mine) {
      pos.push_back(sys.sphere_position()[s]);
      rad.push_back(sys.sphere_radius()[s]);
    }
    run.fill_height = bed_height_columns(pos, rad, R) - z_base;
  }
  say(fmt("filling: settled at t = %.3f s; bed %.1f mm above the plate, highest grain %.1f mm",
          run.fill_end, run.fill_height * 1e3, (run.fill_top - z_base) * 1e3));
  if (run.fill_top > spec.cylinder.height)
    run.warnings.push_back("the bed top (" + std::to_string(run.fill_top * 1e3) +
                           " mm) is above cylinder.height; the virtual extension held it");

  // --- 2. the lift, 3. the heap at rest -------------------------------------------------
  const RestSpec& rest = spec.rest;
  const int n_check = std::max(1, static_cast<int>(std::lround(rest.check_interval / sys.dt())));
  const double lift_start = sys.time();
  t0 = Clock::now();
  sys.set_wall_velocity(cyl_wall, {0, 0, spec.cylinder.lift_speed});
  auto last_print = Clock::now();
  bool clear = false, at_rest = false;
  while (sys.time() - lift_start < rest.max_time) {
    sys.step(n_check);
    v = rms_speed(sys, ps.mass);  // fixed plate spheres carry none
    if (!clear && sys.walls()[cyl_wall].point.z > highest_top()) {
      clear = true;
      sys.set_wall_velocity(cyl_wall, {0, 0, 0});
      run.lift_end = sys.time();
      run.lift_wall_seconds = seconds_since(t0);
      t0 = Clock::now();
      say(fmt("lift: the cylinder is clear of the heap at t = %.3f s (%.1f mm up)", sys.time(),
              sys.walls()[cyl_wall].point.z * 1e3));
    }
    if (seconds_since(last_print) > 2.0) {
      say(std::string(clear ? "heap" : "lift") +
          fmt(": t = %.3f s, rms speed %.4f m/s (rest below %.4f)", sys.time(), v,
              rest.settle_speed));
      last_print = Clock::now();
    }
    if (clear && sys.time() - run.lift_end >= rest.min_time && v < rest.settle_speed) {
      at_rest = true;
      break;
    }
  }
  if (!at_rest) {
    std::ostringstream s;
    s << (clear ? "the heap did not come to rest" : "the lifted cylinder never cleared the heap")
      << " within rest.max_time = " << rest.max_time << " s after the lift started (rms speed " << v
      << " m/s, rest.settle_speed " << rest.settle_speed
      << " m/s); raise rest.max_time or rest.settle_speed";
    throw std::runtime_error(s.str());
  }
  run.rest_end = sys.time();
  run.rest_wall_seconds = seconds_since(t0);
  run.steps = sys.step_count();
  run.rms_speed = v;

  // --- the final state and the angle ----------------------------------------------------
  for (int s : mine) {
    run.sphere_pos.push_back(sys.sphere_position()[s]);
    run.sphere_radius.push_back(sys.sphere_radius()[s]);
    run.sphere_body.push_back(sys.sphere_body()[s]);
  }
  for (int b = 0; b < n_bodies; ++b) {
    run.body_pos.push_back(sys.body_position()[b]);
    run.body_vel.push_back(sys.body_velocity()[b]);
    run.body_omega.push_back(sys.body_angular_velocity()[b]);
  }
  run.body_contact_force.assign(n_bodies, dem::Vec3{});
  for (const dem::ContactRecord& c : sys.contacts()) {
    if (c.body_i < n_bodies) run.body_contact_force[c.body_i] += c.force;
    if (c.body_j >= 0 && c.body_j < n_bodies) run.body_contact_force[c.body_j] -= c.force;
  }
  const double bin = spec.angle.bin_width > 0 ? spec.angle.bin_width : 0.5 * mean_size;
  run.heap = measure_heap(run.sphere_pos, run.sphere_radius, z_base, spec.angle, bin);
  for (const std::string& w : sys.warnings()) run.warnings.push_back(w);
  say(fmt("heap: at rest at t = %.3f s; height %.1f mm, angle %.1f +- %.1f deg", run.rest_end,
          run.heap.height * 1e3, run.heap.angle_deg.mean, run.heap.angle_deg.std));
  if (run.heap.angle_deg.n < spec.angle.sectors)
    run.warnings.push_back(std::to_string(spec.angle.sectors - run.heap.angle_deg.n) +
                           " sector(s) had fewer than 3 profile points on the flank: no angle");
  return run;
}

}  // namespace pipelines

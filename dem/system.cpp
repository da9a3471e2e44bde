#include "dem/system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem/integrate.hpp"
#include "dem/time_step.hpp"

namespace dem {
namespace {

std::string vec_str(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

void check_state(const BodyState& s, const std::string& what) {
  if (!is_finite(s.position) || !is_finite(s.velocity) || !is_finite(s.angular_velocity))
    throw std::invalid_argument(what + ": non-finite position or velocity " + vec_str(s.position));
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
  if (!(settings_.inner_skin_fraction > 0.0 && settings_.inner_skin_fraction <= 1.0))
    throw std::invalid_argument(
        "inner_skin_fraction = " + std::to_string(settings_.inner_skin_fraction) +
        "; expected a value in (0, 1]");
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
      throw std::invalid_argument("template '" + t.name +
                                  "': mass = " + std::to_string(t.mass.mass) + " kg; must be > 0");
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
  const std::string what = "sphere " + std::to_string(bodies_.size());
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument(what + ": radius = " + std::to_string(radius) + " m; must be > 0");
  if (material < 0 || material >= materials_.size())
    throw std::invalid_argument(what + ": material index " + std::to_string(material) +
                                " is not defined");
  check_state(s, what);
  const double rho = materials_.material(material).density;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double inertia = 0.4 * m * radius * radius;
  const int b = n_bodies();
  bodies_.position.push_back(s.position);
  bodies_.velocity.push_back(s.velocity);
  bodies_.angular_velocity.push_back(s.angular_velocity);
  bodies_.angular_momentum.push_back(inertia * s.angular_velocity);
  bodies_.force.push_back({});
  bodies_.torque.push_back({});
  bodies_.orientation.push_back(normalized(s.orientation));
  bodies_.mass.push_back(m);
  bodies_.inv_mass.push_back(1.0 / m);
  bodies_.inertia.push_back({inertia, inertia, inertia});
  bodies_.inv_inertia.push_back({1.0 / inertia, 1.0 / inertia, 1.0 / inertia});
  bodies_.first_sphere.push_back(n_spheres());
  bodies_.n_spheres.push_back(1);
  bodies_.template_index.push_back(-1);
  bodies_.fixed.push_back(0);
  spheres_.position.push_back(s.position);
  spheres_.offset.push_back({});
  spheres_.radius.push_back(radius);
  spheres_.body.push_back(b);
  spheres_.material.push_back(material);
  spheres_.single.push_back(1);
  return b;
}

int System::add_clump(int tmpl, int material, const BodyState& s) {
  if (initialized_) throw std::logic_error("add_clump after initialize()");
  const std::string what = "clump " + std::to_string(bodies_.size());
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
  bodies_.position.push_back(com);
  bodies_.velocity.push_back(s.velocity);
  bodies_.angular_velocity.push_back(s.angular_velocity);
  const Vec3 w_body = rotate_inverse(q, s.angular_velocity);
  bodies_.angular_momentum.push_back(rotate(q, hadamard(e.values, w_body)));
  bodies_.force.push_back({});
  bodies_.torque.push_back({});
  bodies_.orientation.push_back(q);
  bodies_.mass.push_back(m);
  bodies_.inv_mass.push_back(1.0 / m);
  bodies_.inertia.push_back(e.values);
  bodies_.inv_inertia.push_back({1.0 / e.values.x, 1.0 / e.values.y, 1.0 / e.values.z});
  bodies_.first_sphere.push_back(n_spheres());
  bodies_.n_spheres.push_back(static_cast<int32_t>(t.centers.size()));
  bodies_.template_index.push_back(tmpl);
  bodies_.fixed.push_back(0);
  for (std::size_t k = 0; k < t.centers.size(); ++k) {
    const Vec3 offset = rotate_inverse(e.rotation, t.centers[k] - t.mass.center_of_mass);
    spheres_.offset.push_back(offset);
    spheres_.position.push_back(com + rotate(q, offset));
    spheres_.radius.push_back(t.radii[k]);
    spheres_.body.push_back(b);
    spheres_.material.push_back(material);
    spheres_.single.push_back(0);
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
  bodies_.velocity.at(b) = v;
  bodies_.angular_velocity[b] = w;
  const Vec3 w_body = rotate_inverse(bodies_.orientation[b], w);
  bodies_.angular_momentum[b] =
      rotate(bodies_.orientation[b], hadamard(bodies_.inertia[b], w_body));
}

void System::fix_body(int b) {
  bodies_.fixed.at(b) = 1;
  bodies_.velocity[b] = {};
  bodies_.angular_velocity[b] = {};
  bodies_.angular_momentum[b] = {};
}

StiffestContact System::stiffest_contact() const {
  if (!initialized_) throw std::logic_error("stiffest_contact() before initialize()");
  return forces_.stiffest_contact(neighbours_, spheres_, bodies_, walls_, materials_);
}

void System::check_contact_time_step() {
  if (contact_dt_warned_ || !(settings_.contact_dt_fraction > 0.0)) return;
  const StiffestContact c = stiffest_contact();
  if (!c.found || dt_ <= settings_.contact_dt_fraction * c.critical_dt()) return;
  contact_dt_warned_ = true;
  std::ostringstream s;
  s << "dt = " << dt_ << " s is " << dt_ / c.critical_dt()
    << " of the critical step 2 sqrt(m*/k_n) = " << c.critical_dt()
    << " s of the stiffest contact at step " << step_ << " (t = " << time_ << " s: ";
  if (c.wall >= 0)
    s << "sphere " << c.sphere_i << " on wall '" << walls_[c.wall].name << "'";
  else
    s << "spheres " << c.sphere_i << " and " << c.sphere_j;
  s << ", overlap " << c.overlap << " m, k_n = " << c.normal_stiffness
    << " N/m, m* = " << c.effective_mass << " kg); above the limit "
    << settings_.contact_dt_fraction << " the loaded bed may not settle: lower dt_fraction";
  warnings_.push_back(s.str());
}

void System::update_servo_walls() {
  for (int w = 0; w < n_walls(); ++w) {
    Wall& wall = walls_[w];
    if (!wall.servo.enabled) continue;
    // The compressive force of the particles on the wall (they push it against its normal).
    const double load = -dot(forces_.wall_force()[w], wall.normal);
    const double error = wall.servo.target_force - load;
    const ContactForces::WallResponse r =
        forces_.wall_response(w, neighbours_, spheres_, bodies_, walls_, materials_);
    // A step at speed v changes the load by about (k dt + c) v: elastic and damping parts.
    const double response = r.stiffness * dt_ + r.damping;
    const double v_max = wall.servo.max_speed;
    double v = response > 0.0 ? wall.servo.relaxation * error / response
                              : (error > 0.0 ? v_max : (error < 0.0 ? -v_max : 0.0));
    v = std::clamp(v, -v_max, v_max);
    wall.velocity = v * wall.normal;
  }
}

void System::set_wall_servo(int w, const ServoControl& servo) {
  Wall changed = walls_.at(w);
  changed.servo = servo;
  validate(changed);
  walls_[w].servo = servo;
}

void System::set_wall_radius(int w, double radius) {
  Wall changed = walls_.at(w);
  changed.radius = radius;
  validate(changed);
  walls_[w].radius = radius;
  if (initialized_) rebuild();
}

void System::set_wall_servo_target(int w, double target_force_N) {
  Wall& wall = walls_.at(w);
  if (!wall.servo.enabled)
    throw std::invalid_argument("wall '" + wall.name +
                                "': no servo control to set a target force for; give it one "
                                "with set_wall_servo first");
  if (!(std::isfinite(target_force_N) && target_force_N >= 0.0)) {
    std::ostringstream s;
    s << "wall '" << wall.name << "': servo.target_force = " << target_force_N
      << "; expected a finite force >= 0 N";
    throw std::invalid_argument(s.str());
  }
  wall.servo.target_force = target_force_N;
}

void System::apply_wall_programs() {
  for (Wall& w : walls_) {
    if (w.program.empty()) continue;
    Vec3 v{};
    for (const VelocitySegment& seg : w.program)
      if (time_ < seg.until) {
        v = seg.velocity;
        break;
      }
    w.velocity = v;
  }
}

void System::initialize() {
  if (initialized_) throw std::logic_error("initialize() called twice");
  if (n_bodies() == 0) throw std::invalid_argument("the scenario has no particles");
  materials_.mix();
  // Every material pair that can meet needs its interaction.
  std::set<int> used(spheres_.material.begin(), spheres_.material.end());
  for (int a : used) {
    for (int b : used)
      if (!materials_.has_interaction(a, b))
        throw std::invalid_argument("no interaction defined for materials '" +
                                    materials_.material(a).name + "' and '" +
                                    materials_.material(b).name + "'");
    for (const Wall& w : walls_)
      if (!materials_.has_interaction(a, w.material))
        throw std::invalid_argument(
            "no interaction defined for materials '" + materials_.material(a).name + "' and '" +
            materials_.material(w.material).name + "' (wall '" + w.name + "')");
  }
  // Time step from the Rayleigh time of the smallest sphere.
  rayleigh_min_ = 1e300;
  double r_sum = 0.0;
  max_radius_ = 0.0;
  min_radius_ = 1e300;
  for (int s = 0; s < n_spheres(); ++s) {
    min_radius_ = std::min(min_radius_, spheres_.radius[s]);
    const Material& m = materials_.material(spheres_.material[s]);
    rayleigh_min_ = std::min(rayleigh_min_, rayleigh_time(spheres_.radius[s], m.density,
                                                          m.shear_modulus, m.poisson_ratio));
    r_sum += spheres_.radius[s];
    max_radius_ = std::max(max_radius_, spheres_.radius[s]);
  }
  if (settings_.dt > 0.0) {
    dt_ = settings_.dt;
    if (dt_ > rayleigh_min_) {
      std::ostringstream s;
      s << "dt = " << dt_ << " s exceeds the Rayleigh time of the smallest sphere ("
        << rayleigh_min_ << " s); the run would be unstable. Use dt <= " << 0.3 * rayleigh_min_
        << " s or leave dt unset";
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
  const double skin = settings_.skin > 0.0 ? settings_.skin : 0.25 * r_sum / n_spheres();
  neighbours_.set_skin(skin, settings_.inner_skin_fraction * skin);
  forces_.configure(
      {settings_.contact_law, settings_.rolling, dt_, settings_.gravity, settings_.pair_kernel},
      n_bodies(), n_walls());
  initialized_ = true;
  reset_wall_force_sums();
  apply_wall_programs();
  place_spheres(bodies_, spheres_, neighbours_.positions_at_build());
  rebuild();
  forces_.pair_forces(neighbours_, spheres_, bodies_, materials_);
  forces_.gather(neighbours_, spheres_, bodies_, walls_, materials_);
  update_servo_walls();
  check_contact_time_step();
}

void System::rebuild() {
  for (const Vec3& p : spheres_.position)
    if (!is_finite(p)) {
      std::ostringstream s;
      s << "non-finite sphere position at step " << step_ << " (t = " << time_ << " s)";
      throw SimulationError(s.str());
    }
  neighbours_.build(spheres_, walls_, max_radius_);
  forces_.layout(neighbours_, spheres_, n_bodies());
}

void System::check_finite() const {
  // Non-finite state, or a body that moves more than half the smallest sphere radius in one
  // step: the contact detection cannot resolve that step, so the run has become unstable
  // (energy grows without bound) even while every number is still finite.
  const double step_limit = 0.5 * min_radius_;
  for (int b = 0; b < n_bodies(); ++b) {
    if (!is_finite(bodies_.position[b]) || !is_finite(bodies_.velocity[b]) ||
        !is_finite(bodies_.angular_velocity[b])) {
      std::ostringstream s;
      s << "body " << b << " has a non-finite state at step " << step_ << " (t = " << time_
        << " s): position " << vec_str(bodies_.position[b]) << ", velocity "
        << vec_str(bodies_.velocity[b]) << "; the time step (" << dt_
        << " s) may be too large for the contact stiffness";
      throw SimulationError(s.str());
    }
    const double speed = norm(bodies_.velocity[b]);
    if (dt_ * speed > step_limit) {
      std::ostringstream s;
      s << "the simulation is unstable at step " << step_ << " (t = " << time_ << " s): body " << b
        << " moves at " << speed << " m/s, " << dt_ * speed
        << " m in one step, more than half the smallest sphere radius (" << min_radius_
        << " m); the time step (" << dt_
        << " s) is too large for the contacts at these overlaps: lower the time step "
           "(simulation.dt_fraction)";
      throw SimulationError(s.str());
    }
  }
}

void System::step(int n) {
  if (!initialized_) throw std::logic_error("step() before initialize()");
  using Clock = std::chrono::steady_clock;
  auto lap = [t = Clock::now()](double& phase) mutable {
    const Clock::time_point now = Clock::now();
    phase += std::chrono::duration<double>(now - t).count();
    t = now;
  };
  PhaseTimes& pt = phase_times_;
  // The second half kick of a step that another step follows within this call is made in
  // the next step's kick_drift() pass (bitwise the same): nothing in between reads the bodies'
  // velocities (wall programs and the servo read time and wall forces). A step that ends the
  // call or is checked (check_finite()) closes its own.
  bool kick_pending = false;
  for (int s = 0; s < n; ++s) {
    // (1) half kick, drift, rotation, sphere placement; rebuild the lists past skin/2.
    apply_wall_programs();
    lap(pt.other);
    const double max_d2 =
        kick_drift(bodies_, spheres_, dt_, neighbours_.positions_at_build(), kick_pending);
    kick_pending = false;
    drift_walls(walls_, dt_);
    lap(pt.integrate);
    switch (neighbours_.rebuild_kind(max_d2, walls_, spheres_)) {
      case ListUpdate::kRebuild:
        rebuild();
        break;
      case ListUpdate::kRefresh:
        neighbours_.refresh(spheres_);
        forces_.layout(neighbours_, spheres_, n_bodies());
        break;
      case ListUpdate::kNone:
        break;
    }
    lap(pt.rebuild);
    // (2) pair kernel; (3) per body: gather with the wall kernel, second half kick.
    forces_.pair_forces(neighbours_, spheres_, bodies_, materials_);
    lap(pt.pairs);
    forces_.gather(neighbours_, spheres_, bodies_, walls_, materials_);
    lap(pt.gather);
    const bool checked =
        settings_.finite_check_interval > 0 && (step_ + 1) % settings_.finite_check_interval == 0;
    if (s + 1 < n && !checked)
      kick_pending = true;
    else
      half_kick(bodies_, dt_);
    observe_step(kick_pending);
    lap(pt.integrate);
    update_servo_walls();
    ++step_;
    time_ += dt_;
    if (checked) {
      check_finite();
      check_contact_time_step();
    }
    lap(pt.other);
  }
}

void System::reset_wall_force_sums() { wall_force_sum_.assign(walls_.size(), Vec3{}); }

void System::watch_speeds(std::vector<int32_t> bodies, std::vector<double> start) {
  for (int32_t b : bodies)
    if (b < 0 || b >= n_bodies())
      throw std::out_of_range("watch_speeds: body " + std::to_string(b) + " of " +
                              std::to_string(n_bodies()));
  if (start.empty()) start.assign(bodies.size(), 0.0);
  if (start.size() != bodies.size())
    throw std::invalid_argument("watch_speeds: " + std::to_string(start.size()) +
                                " start speeds for " + std::to_string(bodies.size()) + " bodies");
  watched_ = std::move(bodies);
  watched_max_ = std::move(start);
}

void System::reset_watched_speeds() { watched_max_.assign(watched_.size(), 0.0); }

void System::observe_step(bool kick_pending) {
  const std::vector<Vec3>& f = forces_.wall_force();
  for (std::size_t w = 0; w < wall_force_sum_.size(); ++w) wall_force_sum_[w] += f[w];
  const double h = 0.5 * dt_;
  for (std::size_t k = 0; k < watched_.size(); ++k) {
    const int32_t b = watched_[k];
    // A pending kick is made later as vel += (h / m) F (kick_drift); the same expression
    // here gives the step-end velocity bitwise.
    const Vec3 v = kick_pending && !bodies_.fixed[b]
                       ? bodies_.velocity[b] + (h * bodies_.inv_mass[b]) * bodies_.force[b]
                       : bodies_.velocity[b];
    watched_max_[k] = std::max(watched_max_[k], norm(v));
  }
}

std::vector<ContactRecord> System::contacts() const {
  return forces_.records(neighbours_, spheres_, walls_);
}

long System::n_pair_contacts() const { return neighbours_.n_overlapping_pairs(spheres_); }

Energy System::energy() const {
  Energy e;
  for (int b = 0; b < n_bodies(); ++b) {
    e.kinetic_translational += 0.5 * bodies_.mass[b] * norm2(bodies_.velocity[b]);
    const Vec3 wb = rotate_inverse(bodies_.orientation[b], bodies_.angular_velocity[b]);
    e.kinetic_rotational += 0.5 * dot(wb, hadamard(bodies_.inertia[b], wb));
    e.potential -= bodies_.mass[b] * dot(settings_.gravity, bodies_.position[b]);
  }
  e.elastic = forces_.elastic_energy(neighbours_, spheres_, walls_, materials_);
  return e;
}

std::size_t System::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  const BodyArrays& b = bodies_;
  const SphereArrays& s = spheres_;
  std::size_t total = 0;
  total += bytes(b.position) + bytes(b.velocity) + bytes(b.angular_velocity) +
           bytes(b.angular_momentum) + bytes(b.force) + bytes(b.torque) + bytes(b.orientation) +
           bytes(b.mass) + bytes(b.inv_mass) + bytes(b.inertia) + bytes(b.inv_inertia) +
           bytes(b.first_sphere) + bytes(b.n_spheres) + bytes(b.template_index) + bytes(b.fixed);
  total += bytes(s.position) + bytes(s.offset) + bytes(s.radius) + bytes(s.body) +
           bytes(s.material) + bytes(s.single);
  return total + neighbours_.memory_bytes() + forces_.memory_bytes();
}

System::RawState System::raw_state() const {
  RawState s;
  s.time = time_;
  s.step = step_;
  s.pos = bodies_.position;
  s.vel = bodies_.velocity;
  s.omega = bodies_.angular_velocity;
  s.angmom = bodies_.angular_momentum;
  s.force = bodies_.force;
  s.torque = bodies_.torque;
  s.quat = bodies_.orientation;
  for (const Wall& w : walls_) s.wall_points.push_back(w.point);
  for (const Wall& w : walls_) s.wall_velocities.push_back(w.velocity);
  ContactHistory h = neighbours_.history();
  s.pair_i = std::move(h.pair_i);
  s.pair_j = std::move(h.pair_j);
  s.pair_spring = std::move(h.pair_spring);
  s.wall_sphere = std::move(h.wall_sphere);
  s.wall_index = std::move(h.wall_index);
  s.wall_spring = std::move(h.wall_spring);
  return s;
}

void System::restore(const RawState& s) {
  if (!initialized_) throw std::logic_error("restore() before initialize()");
  const std::size_t nb = bodies_.position.size();
  if (s.pos.size() != nb || s.vel.size() != nb || s.quat.size() != nb ||
      s.wall_points.size() != walls_.size() || s.wall_spring.size() != s.wall_sphere.size() ||
      s.wall_index.size() != s.wall_sphere.size() || s.pair_i.size() != s.pair_j.size() ||
      s.pair_i.size() != s.pair_spring.size())
    throw std::invalid_argument("checkpoint does not match this system (body or wall count)");
  time_ = s.time;
  step_ = s.step;
  bodies_.position = s.pos;
  bodies_.velocity = s.vel;
  bodies_.angular_velocity = s.omega;
  bodies_.angular_momentum = s.angmom;
  bodies_.force = s.force;
  bodies_.torque = s.torque;
  bodies_.orientation = s.quat;
  for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].point = s.wall_points[w];
  if (s.wall_velocities.size() == walls_.size())
    for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].velocity = s.wall_velocities[w];
  // Rebuild the lists at the restored positions, then put the saved springs back by key.
  neighbours_.forget();
  place_spheres(bodies_, spheres_, neighbours_.positions_at_build());
  rebuild();
  neighbours_.restore_history(
      {s.pair_i, s.pair_j, s.pair_spring, s.wall_sphere, s.wall_index, s.wall_spring});
}

}  // namespace dem

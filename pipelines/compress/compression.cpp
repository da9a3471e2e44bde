#include "pipelines/compress/compression.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "pipelines/common/hash.hpp"
#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/checkpoint.hpp"
#include "pipelines/compress/deposition.hpp"

namespace pipelines {
namespace {

using Clock = SteadyClock;

/// The platen is seated when its stress stays at or above compression.seating_stress over
/// the first row and this many more (docs/compress.md).
constexpr int kSeatRows = 5;
/// A warning when the platen first carries load more than this fraction of H0 above the
/// bed's mean surface (protruding grains carry it: 5 % of strain before the bulk is reached).
constexpr double kSeatedAboveWarn = 0.05;

/// The state now; `keep_contacts` false drops the contact list (animation frames), the
/// resultant force per body is kept either way.
StateSnapshot take_snapshot(const dem::System& sys, const std::string& label, long step,
                            double time, double strain, double stress, double platen_z,
                            bool keep_contacts = true) {
  StateSnapshot s;
  s.label = label;
  s.step = step;
  s.time = time;
  s.strain = strain;
  s.stress = stress;
  s.platen_z = platen_z;
  s.body_pos = sys.body_position();
  s.body_vel = sys.body_velocity();
  s.body_omega = sys.body_angular_velocity();
  s.body_quat = sys.body_orientation();
  s.sphere_pos = sys.sphere_position();
  s.contacts = sys.contacts();
  s.body_contact_force.assign(sys.n_bodies(), dem::Vec3{});
  for (const dem::ContactRecord& c : s.contacts) {
    s.body_contact_force[c.body_i] += c.force;
    if (c.body_j >= 0) s.body_contact_force[c.body_j] -= c.force;
  }
  if (!keep_contacts) s.contacts = {};
  return s;
}

/// Appends one sample of every tracked particle's path and restarts their running speed
/// maxima (dem watches the tracked particles' speeds at every step end: watch_speeds()).
void sample_tracked(dem::System& sys, CompressionRun& run, long step, double time, double strain) {
  const auto& pos = sys.body_position();
  const auto& omega = sys.body_angular_velocity();
  const std::vector<double>& max_speed = sys.watched_max_speeds();
  for (std::size_t k = 0; k < run.tracked.size(); ++k) {
    const std::int32_t b = run.tracked[k];
    run.trajectory.push_back({step, time, strain, b, pos[b], omega[b], max_speed[k]});
  }
  sys.reset_watched_speeds();
}

/// Writes a checkpoint when one is due (step or wall-clock interval) or requested, and turns
/// a stop request into RunInterrupted once the checkpoint is on disk.
/// Everything a checkpoint (or a saved bed) holds of a run at a loop boundary.
CompressCheckpoint checkpoint_of(const dem::System& sys, const CompressionRun& run,
                                 const RunCursor& cursor, RunIdentity identity) {
  CompressCheckpoint ck;
  ck.identity = std::move(identity);
  ck.cursor = cursor;
  ck.dem = sys.raw_state();
  ck.bed = run.bed;
  ck.initial_height = run.initial_height;
  ck.curve = run.curve;
  ck.snapshots = run.snapshots;
  ck.tracked = run.tracked;
  ck.trajectory = run.trajectory;
  // While particles are tracked, dem holds their running speed maxima (watch_speeds()).
  ck.tracked_max_speed = run.tracked.empty() ? run.tracked_max_speed : sys.watched_max_speeds();
  ck.animation = run.animation;
  ck.warnings = run.warnings;
  for (const std::string& w : sys.warnings())
    if (std::find(ck.warnings.begin(), ck.warnings.end(), w) == ck.warnings.end())
      ck.warnings.push_back(w);
  return ck;
}

class Checkpointer {
 public:
  Checkpointer(const RunControl* control, const CheckpointSpec& spec, long step_now)
      : c_(control), spec_(spec), last_step_(step_now), last_wall_(Clock::now()) {}

  void at_boundary(const dem::System& sys, const CompressionRun& run, const RunCursor& cursor,
                   const std::function<void(const std::string&)>& say) {
    if (!c_) return;
    const bool stop = c_->stop_requested && c_->stop_requested();
    const bool by_steps =
        spec_.step_interval > 0 && sys.step_count() - last_step_ >= spec_.step_interval;
    const bool by_wall =
        spec_.wall_interval > 0 && seconds_since(last_wall_) >= spec_.wall_interval;
    if (!stop && !by_steps && !by_wall) return;
    const std::string where =
        std::string(cursor.phase == RunCursor::Phase::kDeposition ? "deposition" : "loading") +
        " step " + std::to_string(sys.step_count()) + fmt(", t = %.4f s", sys.time());
    if (c_->checkpoint_file.empty()) {
      if (stop) throw RunInterrupted("interrupted during " + where + " (no checkpoint file)", {});
      return;
    }
    write_checkpoint(c_->checkpoint_file, checkpoint_of(sys, run, cursor, c_->identity));
    last_step_ = sys.step_count();
    last_wall_ = Clock::now();
    if (stop)
      throw RunInterrupted(
          "interrupted during " + where + "; checkpoint written to " + c_->checkpoint_file.string(),
          c_->checkpoint_file);
    if (say) say("checkpoint at " + where + ": " + c_->checkpoint_file.string());
  }

 private:
  const RunControl* c_;
  CheckpointSpec spec_;
  long last_step_;
  Clock::time_point last_wall_;
};

}  // namespace

double bed_height_columns(const std::vector<dem::Vec3>& pos, const std::vector<double>& rad,
                          double R) {
  constexpr int kN = 10;
  std::vector<double> top(kN * kN, -1.0);
  const double h = 2 * R / kN;
  for (std::size_t s = 0; s < pos.size(); ++s) {
    const int ix = std::clamp(static_cast<int>((pos[s].x + R) / h), 0, kN - 1);
    const int iy = std::clamp(static_cast<int>((pos[s].y + R) / h), 0, kN - 1);
    top[iy * kN + ix] = std::max(top[iy * kN + ix], pos[s].z + rad[s]);
  }
  double sum = 0;
  int n = 0;
  for (int iy = 0; iy < kN; ++iy)
    for (int ix = 0; ix < kN; ++ix) {
      const double cx = -R + (ix + 0.5) * h, cy = -R + (iy + 0.5) * h;
      if (std::hypot(cx, cy) > 0.8 * R || top[iy * kN + ix] < 0) continue;
      sum += top[iy * kN + ix];
      ++n;
    }
  if (n == 0) return *std::max_element(top.begin(), top.end());
  return sum / n;
}

namespace {

/// Factory, placement and the system (walls, clumps), nothing stepped yet. Deterministic in
/// (spec, seed): a resumed run rebuilds exactly this and restores its saved state over it.
DepositedBed build_bed(const CompressSpec& spec, std::uint64_t seed, const ProgressFn& say) {
  CompressionRun run;
  run.drum_radius = 0.5 * spec.drum.diameter;
  run.area = std::numbers::pi * run.drum_radius * run.drum_radius;
  run.platen_radius =
      spec.loading.platen_diameter > 0 ? 0.5 * spec.loading.platen_diameter : run.drum_radius;
  run.platen_area = std::numbers::pi * run.platen_radius * run.platen_radius;

  // --- particles and placement ----------------------------------------------------------
  run.particles = make_particles(spec.factory, seed);
  const ParticleSet& ps = run.particles;
  double size_sum = 0;
  for (const Particle& p : ps.particles) size_sum += p.size;
  run.mean_size = size_sum / ps.particles.size();
  const double solid_height = ps.volume / run.area;
  const double fill_height = spec.deposition.fill_height > 0
                                 ? spec.deposition.fill_height
                                 : std::max(spec.drum.height, 4.0 * solid_height);
  say(fmt("factory: %.0f particles, %.0f spheres, %.4f kg; placing in a %.0f mm fill cylinder",
          double(ps.particles.size()), double(ps.n_spheres), ps.mass, fill_height * 1e3));
  if (ps.n_sphere_particles > 0)
    say(fmt("factory: %.0f fines below %.1f mm are single spheres", double(ps.n_sphere_particles),
            spec.factory.sphere_below * 1e3));
  const std::vector<Placement> place = place_particles(ps, run.drum_radius, fill_height, seed + 1);

  // --- the system: floor, drum (extended upward to the fill height), platen -------------
  dem::System sys(spec.settings, spec.materials);
  dem::Wall floor;
  floor.name = "floor";
  floor.material = spec.wall_material;
  floor.point = {0, 0, 0};
  floor.normal = {0, 0, 1};
  run.floor_wall = sys.add_wall(floor);
  dem::Wall drum;
  drum.name = "drum";
  drum.kind = dem::WallKind::kCylinder;
  drum.material = spec.wall_material;
  drum.normal = {0, 0, 1};
  drum.radius = run.drum_radius;
  drum.length = std::max(spec.drum.height, fill_height) + 0.01;
  run.drum_wall = sys.add_wall(drum);
  dem::Wall platen;
  platen.name = "platen";
  platen.material = spec.wall_material;
  platen.point = {0, 0, drum.length};
  platen.normal = {0, 0, -1};
  platen.radius = run.platen_radius;  // a finite disc: the full platen or an indenter ...
  // ... on a solid rod reaching above the drum, as the press's indenter: particles pushed
  // aside by its rim meet its side, never a free back face to ride or fall through.
  platen.thickness = drum.length;
  run.platen_wall = sys.add_wall(platen);
  for (std::size_t i = 0; i < ps.particles.size(); ++i) {
    const int t = sys.add_template(ps.templates[ps.particles[i].tmpl]);
    dem::BodyState st;
    st.position = place[i].position;
    st.orientation = place[i].orientation;
    st.velocity = {0, 0, -spec.deposition.initial_speed};
    sys.add_clump(t, spec.particle_material, st);
  }
  sys.initialize();
  run.warnings = sys.warnings();
  run.dt = sys.dt();
  run.rayleigh_time = sys.rayleigh_time_min();
  run.n_spheres = sys.n_spheres();
  run.sphere_radius = sys.sphere_radius();
  run.sphere_body = sys.sphere_body();
  run.body_first_sphere = sys.body_first_sphere();
  run.body_sphere_count = sys.body_sphere_count();
  say(fmt("system: dt = %.3g s (%.2f x the smallest Rayleigh time %.3g s)", sys.dt(),
          sys.dt() / sys.rayleigh_time_min(), sys.rayleigh_time_min()));
  return DepositedBed{std::move(sys), std::move(run)};
}

/// Highest sphere top [m].
double highest_top(const dem::System& sys, const std::vector<double>& radius) {
  double top = -std::numeric_limits<double>::infinity();
  for (int s = 0; s < sys.n_spheres(); ++s)
    top = std::max(top, sys.sphere_position()[s].z + radius[s]);
  return top;
}

/// Levels the top of a settled bed (compression.level_stress), as a lab levels its sample:
/// the platen, widened to the drum's diameter, comes down from the highest grain at
/// level_speed (default the loading rate) until its stress (force / drum area, averaged
/// over rows as the curve's) has reached level_stress in kSeatRows rows running; then it is
/// lifted off at once (the elastic energy at a few kPa is negligible and the bed settles
/// again after), parked where it was and given back its own diameter. No checkpoint is
/// taken inside: a run interrupted here resumes from the last deposition check.
void level_top(DepositedBed& bed, const CompressSpec& spec, const ProgressFn& say) {
  dem::System& sys = bed.system;
  CompressionRun& run = bed.run;
  const LoadingSpec& L = spec.loading;
  const auto t0 = Clock::now();
  const long step0 = sys.step_count();
  const int w = run.platen_wall;
  const double v = L.level_speed > 0 ? L.level_speed : L.rate;
  const double h_before =
      bed_height_columns(sys.sphere_position(), run.sphere_radius, run.drum_radius);
  const double top_before = highest_top(sys, run.sphere_radius);
  const dem::Vec3 parked = sys.walls()[w].point;
  const bool widen = run.platen_radius < run.drum_radius;
  if (widen) sys.set_wall_radius(w, run.drum_radius);
  sys.set_wall_position(w, {0, 0, top_before});
  sys.set_wall_velocity(w, {0, 0, -v});
  say(fmt("levelling: a %.0f mm platen down at %.3g m/s from the highest top (%.1f mm, %.1f mm "
          "above the mean surface)",
          2e3 * run.drum_radius, v, top_before * 1e3, (top_before - h_before) * 1e3) +
      fmt(" until it carries %.3g kPa", L.level_stress * 1e-3));
  const long row = std::max(1L, std::lround(L.record_strain * h_before / (v * sys.dt())));
  int held = 0;
  while (held < kSeatRows) {
    sys.reset_wall_force_sums();
    sys.step(static_cast<int>(row));
    held = sys.wall_force_sums()[w].z / row / run.area >= L.level_stress ? held + 1 : 0;
    const double z = sys.walls()[w].point.z;
    if (held == 0 && z < 0.5 * h_before)
      throw std::runtime_error(
          fmt("levelling: the platen is at %.1f mm, half the bed height %.1f mm, and has never "
              "carried compression.level_stress = %.3g kPa; lower it",
              z * 1e3, h_before * 1e3, L.level_stress * 1e-3));
  }
  BedState& b = run.bed;
  b.level_stress = L.level_stress;
  b.level_height_before = h_before;
  b.level_top_max_before = top_before;
  b.level_platen_z = sys.walls()[w].point.z;
  b.level_end_time = sys.time();
  b.level_steps = sys.step_count() - step0;
  sys.set_wall_velocity(w, {0, 0, 0});
  sys.set_wall_position(w, parked);
  if (widen) sys.set_wall_radius(w, run.platen_radius);
  b.level_wall_seconds = seconds_since(t0);
  say(fmt(
      "levelling: carried %.3g kPa with its face at %.1f mm after %.0f steps (%.0f s); "
      "lifted off, the bed settles again",
      L.level_stress * 1e-3, b.level_platen_z * 1e3, double(b.level_steps), b.level_wall_seconds));
}

/// Deposition under gravity from the system's current time until the rms speed is below
/// settle_speed, the levelling of the top (compression.level_stress) and settling again,
/// then the bed statistics. A bed already levelled (a saved one) is not levelled again.
void settle(DepositedBed& bed, const CompressSpec& spec, const ProgressFn& say, Checkpointer& ck,
            RunCursor& cursor) {
  dem::System& sys = bed.system;
  CompressionRun& run = bed.run;
  const ParticleSet& ps = run.particles;
  const auto t_dep = Clock::now();
  double counted = 0;  // wall seconds of this session already added to the cursor
  auto between_checks = [&](double v) {
    run.bed.rms_speed = v;
    cursor.deposition_wall_seconds += seconds_since(t_dep) - counted;
    counted = seconds_since(t_dep);
    ck.at_boundary(sys, run, cursor, say);
  };
  if (!cursor.levelled) {
    run.bed.rms_speed =
        deposit_until_settled(sys, spec.deposition, ps.mass, "deposition", say, between_checks);
    if (spec.loading.level_stress > 0 && run.bed.level_stress == 0) {
      level_top(bed, spec, say);
      cursor.levelled = true;
    }
  }
  if (cursor.levelled) {
    // The deposition rule again, its times counted from the lift-off.
    DepositionSpec again = spec.deposition;
    again.min_time = run.bed.level_end_time;
    again.max_time = run.bed.level_end_time + spec.deposition.max_time;
    run.bed.rms_speed =
        deposit_until_settled(sys, again, ps.mass, "settling after levelling", say, between_checks);
  }
  run.bed.time = sys.time();
  run.bed.steps = sys.step_count();
  cursor.deposition_wall_seconds += seconds_since(t_dep) - counted;
  run.bed.wall_seconds = cursor.deposition_wall_seconds;
  run.bed.height = bed_height_columns(sys.sphere_position(), run.sphere_radius, run.drum_radius);
  run.bed.top_max = highest_top(sys, run.sphere_radius);
  run.bed.porosity = 1.0 - ps.volume / (run.area * run.bed.height);
  run.bed.dry_density = ps.mass / (run.area * run.bed.height);
  say(
      fmt("deposition: settled at t = %.3f s; bed height %.1f mm, porosity %.3f, dry density %.0f "
          "kg/m^3",
          run.bed.time, run.bed.height * 1e3, run.bed.porosity, run.bed.dry_density));
  if (run.bed.top_max > spec.drum.height)
    run.warnings.push_back("the bed top (" + std::to_string(run.bed.top_max * 1e3) +
                           " mm) is above the drum height; the virtual extension holds it");
  cursor.phase = RunCursor::Phase::kLoading;
}

/// Loading by the platen. Fresh (`resumed` false): the platen is put on the highest particle
/// and the initial state stored; resumed: everything so far comes from the checkpoint.
CompressionRun load(DepositedBed bed, const CompressSpec& spec, const ProgressFn& say,
                    Checkpointer& ck, RunCursor& cursor, bool resumed) {
  dem::System& sys = bed.system;
  CompressionRun run = std::move(bed.run);
  const ParticleSet& ps = run.particles;
  auto last_print = Clock::now();

  // --- loading ----------------------------------------------------------------------------
  // The platen starts on the highest grain and moves down at the constant rate. The curve
  // starts when it first carries the seating stress (rows before are the approach, not
  // strain); from there the bed height is H0 = the mean surface after deposition minus the
  // platen travel, so strain, porosity and dry density share one height.
  // Under stress control the platen approaches at the servo's speed limit in the same way
  // until it is seated; from the seating row (program time 0) it is a servo wall whose
  // target force follows the program (stress_program.hpp), set before every step.
  if (!resumed) {
    run.initial_height = run.bed.height;
    sys.set_wall_position(run.platen_wall, {0, 0, run.bed.top_max});
  }
  const double h0 = run.initial_height;
  const LoadingSpec& L = spec.loading;
  const bool stress_control = L.control == LoadControl::kStress;
  run.stress_controlled = stress_control;
  const double v_max = stress_control && L.servo_max_speed > 0 ? L.servo_max_speed : L.rate;
  // A resumed seated servo platen keeps the speed the servo gave it (the checkpoint's).
  if (!(stress_control && resumed && cursor.seated))
    sys.set_wall_velocity(run.platen_wall, {0, 0, -v_max});
  const long record_every = std::max(1L, std::lround(L.record_strain * h0 / (L.rate * sys.dt())));
  const long step0 = run.bed.steps;  // loading starts where deposition ended
  const double time0 = run.bed.time;
  const double rho = spec.materials.material(spec.particle_material).density;
  // Program time: from the seating row (the curve's first).
  auto program_time = [&] {
    return run.curve.empty() ? 0.0 : (sys.time() - time0) - run.curve.front().time;
  };
  auto servo_for = [&](double target_stress) {
    dem::ServoControl c;
    c.enabled = true;
    c.target_force = target_stress * run.platen_area;
    c.max_speed = v_max;
    c.relaxation = L.servo_relaxation;
    return c;
  };
  double z_row_start = sys.walls()[run.platen_wall].point.z;
  StressTarget row_target;  // stress control: the program's target at the last row point_now made
  auto point_now = [&](double f_platen, double f_floor) {
    CurvePoint p;
    p.step = sys.step_count() - step0;
    p.time = sys.time() - time0;
    p.platen_z = sys.walls()[run.platen_wall].point.z;
    p.strain = cursor.seated ? (cursor.seating_z - p.platen_z) / h0 : 0.0;
    p.stress = f_platen / run.platen_area;
    p.stress_bottom = f_floor / run.area;
    p.height = h0 * (1.0 - p.strain);
    p.porosity = 1.0 - ps.volume / (run.area * p.height);
    const dem::Energy e = sys.energy();
    p.kinetic = e.kinetic_translational + e.kinetic_rotational;
    p.elastic = e.elastic;
    // Stress control: the platen's mean speed over the row instead of the set rate.
    const double v =
        stress_control ? std::abs(z_row_start - p.platen_z) / (record_every * sys.dt()) : L.rate;
    p.inertial_number =
        p.stress > 0 ? (v / p.height) * run.mean_size * std::sqrt(rho / p.stress) : 0.0;
    p.contacts = sys.n_pair_contacts();
    if (stress_control) {
      row_target = stress_target(L.program, L.seating_stress, program_time());
      p.target_stress = row_target.stress;
    }
    return p;
  };
  double& next_snapshot = cursor.next_snapshot;
  // The loading animation: a frame every vtk_animation_strain from seating, and the final one.
  const double anim = spec.output.vtk ? spec.output.vtk_animation_strain : 0.0;
  auto animation_frame = [&](const CurvePoint& p) {
    run.animation.push_back(take_snapshot(sys, fmt("strain %.3f", p.strain), p.step, p.time,
                                          p.strain, p.stress, p.platen_z, false));
  };
  std::uint64_t& next_user = cursor.next_user;
  const auto t_load = Clock::now();
  double counted = 0;  // wall seconds of this session already added to the cursor
  last_print = t_load;
  double last_print_stress = 0, last_print_wall = 0;
  // Paths of the tracked particles: sampled every trajectory_interval steps from seating on.
  run.trajectory_interval = spec.analysis.trajectory_interval_steps;
  const double slab = section_slab(spec.analysis, run.mean_size);
  auto strain_now = [&] {
    return cursor.seated ? (cursor.seating_z - sys.walls()[run.platen_wall].point.z) / h0 : 0.0;
  };
  // A resumed run's tracked particles are watched again from their saved maxima.
  if (!run.tracked.empty()) sys.watch_speeds(run.tracked, run.tracked_max_speed);
  while (true) {
    // A row: record_every steps, in as few step(n) calls as the row allows (dem sums the
    // wall forces and watches the tracked speeds at every step end, bitwise what one
    // step(1) call at a time read): a call ends at each path sample, and the servo
    // platen's target follows the program step by step.
    sys.reset_wall_force_sums();
    z_row_start = sys.walls()[run.platen_wall].point.z;
    for (long k = 0; k < record_every;) {
      long n = record_every - k;
      if (stress_control && cursor.seated) {
        // The servo is switched on at the first seated step (or restored on with a
        // checkpoint); after that only its target follows the program.
        const double target = stress_target(L.program, L.seating_stress, program_time()).stress *
                              (1.0 + cursor.servo_trim);
        if (sys.walls()[run.platen_wall].servo.enabled)
          sys.set_wall_servo_target(run.platen_wall, target * run.platen_area);
        else
          sys.set_wall_servo(run.platen_wall, servo_for(target));
        n = 1;
      }
      // Steps to the next path sample (the call ends there).
      const long to_sample =
          run.tracked.empty()
              ? 0
              : run.trajectory_interval - (sys.step_count() - step0 - run.trajectory.front().step) %
                                              run.trajectory_interval;
      if (!run.tracked.empty()) n = std::min(n, to_sample);
      sys.step(static_cast<int>(n));
      k += n;
      if (!run.tracked.empty() && n == to_sample)
        sample_tracked(sys, run, sys.step_count() - step0, sys.time() - time0, strain_now());
    }
    const double fp = sys.wall_force_sums()[run.platen_wall].z;
    const double ff = -sys.wall_force_sums()[run.floor_wall].z;
    if (!cursor.seated) {
      if (fp / record_every / run.platen_area < L.seating_stress) {
        // max_strain counts from seating; a platen halfway down the bed and still not
        // carrying the seating stress means a broken test, not a soft one.
        const double z = sys.walls()[run.platen_wall].point.z;
        if (z < 0.5 * h0)
          throw std::runtime_error(
              fmt("loading: the platen is at %.1f mm, half the bed height H0 = %.1f mm, and has "
                  "never carried compression.seating_stress = %.3g kPa; lower it",
                  z * 1e3, h0 * 1e3, L.seating_stress * 1e-3));
        cursor.loading_wall_seconds += seconds_since(t_load) - counted;
        counted = seconds_since(t_load);
        ck.at_boundary(sys, run, cursor, say);
        continue;
      }
      cursor.seated = true;
      cursor.seat_rows = 0;
      cursor.seating_z = sys.walls()[run.platen_wall].point.z;
      run.seating_z = cursor.seating_z;
      run.curve.push_back(point_now(fp / record_every, ff / record_every));
      const CurvePoint& p0 = run.curve.back();
      run.snapshots.push_back(
          take_snapshot(sys, "initial", p0.step, p0.time, 0, p0.stress, p0.platen_z));
      run.tracked = choose_tracked(sys.body_position(), spec.analysis.trajectory_particles, slab);
      run.trajectory.clear();
      run.tracked_max_speed.clear();
      for (const std::int32_t b : run.tracked)
        run.tracked_max_speed.push_back(dem::norm(sys.body_velocity()[b]));
      sys.watch_speeds(run.tracked, run.tracked_max_speed);
      sample_tracked(sys, run, p0.step, p0.time, 0.0);
      next_snapshot = L.snapshot_strain;
      next_user = 0;
      if (anim > 0) {
        animation_frame(p0);
        cursor.next_animation = anim;
      }
      continue;
    }
    const CurvePoint p = point_now(fp / record_every, ff / record_every);
    if (cursor.seat_rows < kSeatRows) {
      // Seated only if the load holds: a grain knocked by the moving platen gives a
      // transient that depends on the rate, not a bed carrying load. Below the seating
      // stress within kSeatRows rows, the start is taken back.
      if (p.stress < L.seating_stress) {
        cursor.seated = false;
        cursor.seat_rows = 0;
        cursor.servo_trim = 0;
        run.curve.clear();
        run.snapshots.clear();
        run.tracked.clear();
        run.trajectory.clear();
        run.tracked_max_speed.clear();
        sys.watch_speeds({});
        run.animation.clear();
        next_user = 0;
        if (stress_control) {  // back to the approach; the program starts again at seating
          sys.set_wall_servo(run.platen_wall, dem::ServoControl{});
          sys.set_wall_velocity(run.platen_wall, {0, 0, -v_max});
        }
        continue;
      }
      ++cursor.seat_rows;
    }
    run.curve.push_back(p);
    if (stress_control && row_target.holding)
      cursor.servo_trim =
          next_servo_trim(cursor.servo_trim, p.stress, p.target_stress, record_every * sys.dt());
    if (p.strain >= next_snapshot) {
      run.snapshots.push_back(take_snapshot(sys, fmt("strain %.3f", p.strain), p.step, p.time,
                                            p.strain, p.stress, p.platen_z));
      while (next_snapshot <= p.strain) next_snapshot += L.snapshot_strain;
    }
    if (anim > 0 && p.strain >= cursor.next_animation) {
      animation_frame(p);
      while (cursor.next_animation <= p.strain) cursor.next_animation += anim;
    }
    while (next_user < spec.analysis.stresses.size() &&
           p.stress >= spec.analysis.stresses[next_user]) {
      run.snapshots.push_back(
          take_snapshot(sys, fmt("stress %g MPa", spec.analysis.stresses[next_user] * 1e-6), p.step,
                        p.time, p.strain, p.stress, p.platen_z));
      ++next_user;
    }
    const double wall = seconds_since(t_load);
    if (stress_control && wall - last_print_wall > 2.0) {
      const double end = step_times(L.program).back().end;
      say(fmt("loading: step %.0f  stress %.3f MPa (target %.3f)  strain %.4f", double(p.step),
              p.stress * 1e-6, p.target_stress * 1e-6, p.strain) +
          fmt(", program t = %.4f of %.4f s", p.time - run.curve.front().time, end));
      last_print_wall = wall;
    } else if (wall - last_print_wall > 2.0) {
      const double rate = (p.stress - last_print_stress) / (wall - last_print_wall);
      const double by_stress = rate > 0 ? (L.target_stress - p.stress) / rate : 1e300;
      const double strain_rate = p.strain / wall;
      const double by_strain = strain_rate > 0 ? (L.max_strain - p.strain) / strain_rate : 1e300;
      say(fmt("loading: step %.0f  stress %.3f MPa  strain %.4f  ~%.0f s left", double(p.step),
              p.stress * 1e-6, p.strain, std::min(by_stress, by_strain)));
      last_print_stress = p.stress;
      last_print_wall = wall;
    }
    if (cursor.seat_rows == kSeatRows) {
      ++cursor.seat_rows;
      say(
          fmt("loading: the platen carries the seating stress from %.2f mm below the highest "
              "grain: strain 0 there, bed height H0 = %.1f mm",
              (run.bed.top_max - cursor.seating_z) * 1e3, h0 * 1e3));
    }
    if (stress_control && row_target.done) {
      run.target_reached = true;
      run.stop_reason =
          fmt("stress program completed: %.0f steps, the last (%.3g MPa) held %.4g s",
              double(L.program.size()), L.program.back().stress * 1e-6, L.program.back().hold) +
          fmt(", final strain %.4f", p.strain);
      break;
    }
    if (!stress_control && p.stress >= L.target_stress) {
      run.target_reached = true;
      run.stop_reason =
          fmt("target stress %.3g MPa reached at strain %.4f", L.target_stress * 1e-6, p.strain);
      break;
    }
    if (stress_control && p.strain >= L.max_strain) {
      run.stop_reason =
          fmt("stress program NOT completed: stopped at the strain limit %.3f with stress %.3f "
              "MPa (target %.3f MPa); results kept",
              L.max_strain, p.stress * 1e-6, p.target_stress * 1e-6);
      break;
    }
    if (p.strain >= L.max_strain) {
      run.stop_reason =
          fmt("target stress %.3g MPa NOT reached: stopped at the strain limit %.3f "
              "with stress %.3f MPa; results kept",
              L.target_stress * 1e-6, L.max_strain, p.stress * 1e-6);
      break;
    }
    cursor.loading_wall_seconds += wall - counted;
    counted = wall;
    ck.at_boundary(sys, run, cursor, say);
  }
  cursor.loading_wall_seconds += seconds_since(t_load) - counted;
  const CurvePoint& last = run.curve.back();
  run.snapshots.push_back(
      take_snapshot(sys, "final", last.step, last.time, last.strain, last.stress, last.platen_z));
  if (!run.tracked.empty() && run.trajectory.back().step != last.step)
    sample_tracked(sys, run, last.step, last.time, last.strain);
  if (anim > 0 && (run.animation.empty() || run.animation.back().step != last.step))
    run.animation.push_back(take_snapshot(sys, "final", last.step, last.time, last.strain,
                                          last.stress, last.platen_z, false));
  run.loading_steps = sys.step_count() - step0;
  run.loading_wall_seconds = cursor.loading_wall_seconds;
  run.walls = sys.walls();
  if (const double above = run.seating_z - run.bed.height; above > kSeatedAboveWarn * h0)
    run.warnings.push_back(
        fmt("the platen first carried load %.1f mm above the bed's mean surface (H0 = %.1f mm; ",
            above * 1e3, h0 * 1e3) +
        fmt("the highest grain top is %.1f mm above it): up to strain %.3f ",
            (run.bed.top_max - run.bed.height) * 1e3, above / h0) +
        "it pushes protruding grains into the bed rather than compressing it, and a protruding "
        "grain that gives way can unload the platen entirely (a stress drop of the report; "
        "docs/compress.md, \"Protruding grains\")");
  for (const std::string& w : sys.warnings())
    if (std::find(run.warnings.begin(), run.warnings.end(), w) == run.warnings.end())
      run.warnings.push_back(w);
  say("loading: " + run.stop_reason);
  return run;
}

ProgressFn sayer(const ProgressFn& progress) {
  return [progress](const std::string& s) {
    if (progress) progress(s);
  };
}

}  // namespace

DepositedBed deposit_bed(const CompressSpec& spec, std::uint64_t seed, const ProgressFn& progress,
                         const RunControl* control) {
  const ProgressFn say = sayer(progress);
  DepositedBed bed = build_bed(spec, seed, say);
  Checkpointer ck(control, spec.checkpoint, bed.system.step_count());
  RunCursor cursor;
  settle(bed, spec, say, ck, cursor);
  return bed;
}

CompressionRun load_bed(DepositedBed bed, const CompressSpec& spec, const ProgressFn& progress,
                        const RunControl* control) {
  Checkpointer ck(control, spec.checkpoint, bed.system.step_count());
  RunCursor cursor;
  cursor.phase = RunCursor::Phase::kLoading;
  cursor.deposition_wall_seconds = bed.run.bed.wall_seconds;
  return load(std::move(bed), spec, sayer(progress), ck, cursor, false);
}

CompressionRun run_compression(const CompressSpec& spec, std::uint64_t seed,
                               const ProgressFn& progress, const RunControl* control) {
  const ProgressFn say = sayer(progress);
  DepositedBed bed = build_bed(spec, seed, say);
  Checkpointer ck(control, spec.checkpoint, bed.system.step_count());
  RunCursor cursor;
  settle(bed, spec, say, ck, cursor);
  return load(std::move(bed), spec, say, ck, cursor, false);
}

std::uint64_t sample_hash(const CompressionRun& run) {
  Hash h;
  auto add_double = [&h](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    h.add(buf);
  };
  add_double(run.drum_radius);
  h.add(std::to_string(run.sphere_radius.size()));
  for (double r : run.sphere_radius) add_double(r);
  for (std::int32_t f : run.body_first_sphere) h.add(std::to_string(f));
  return h.h == 0 ? 1 : h.h;  // 0 means "not a saved bed"
}

void write_saved_bed(const std::filesystem::path& file, const DepositedBed& bed,
                     RunIdentity identity) {
  identity.sample_hash = sample_hash(bed.run);
  RunCursor cursor;
  cursor.phase = RunCursor::Phase::kLoading;
  cursor.deposition_wall_seconds = bed.run.bed.wall_seconds;
  write_checkpoint(file, checkpoint_of(bed.system, bed.run, cursor, std::move(identity)));
}

CompressionRun load_saved_bed(const CompressSpec& spec, const CompressCheckpoint& saved,
                              const std::filesystem::path& bed_file, const ProgressFn& progress,
                              const RunControl* control) {
  const std::string where = bed_file.string();
  if (saved.identity.sample_hash == 0 || saved.cursor.phase != RunCursor::Phase::kLoading ||
      !saved.curve.empty())
    throw std::runtime_error(where +
                             ": not a saved bed (a checkpoint of a running test; continue it "
                             "with gangue compress --resume, or save a bed with --deposit-only)");
  const ProgressFn say = sayer(progress);
  DepositedBed bed = build_bed(spec, saved.identity.seed, say);
  if (sample_hash(bed.run) != saved.identity.sample_hash)
    throw std::runtime_error(
        where + ": the bed holds another sample than this configuration makes with seed " +
        std::to_string(saved.identity.seed) + " (bed from " + saved.identity.config_file +
        "); the sample, grading, shapes, drum and seed must be the bed's");
  try {
    bed.system.restore(saved.dem);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  bed.run.bed = saved.bed;
  bed.run.bed_file = where;
  say("bed " + where +
      fmt(" restored (%.1f mm, porosity %.3f); settling it under this configuration",
          saved.bed.height * 1e3, saved.bed.porosity));
  // The settling rule's times count from the restore: at least deposition.min_time of
  // re-settling, so that a bed restored with softer contacts has sunk under its weight.
  CompressSpec resettle = spec;
  resettle.deposition.min_time += bed.system.time();
  resettle.deposition.max_time += bed.system.time();
  Checkpointer ck(control, spec.checkpoint, bed.system.step_count());
  RunCursor cursor;  // the wall time of this run only: the saved deposition is the bed's
  settle(bed, resettle, say, ck, cursor);
  return load(std::move(bed), spec, say, ck, cursor, false);
}

CompressionRun resume_compression(const CompressSpec& spec, const CompressCheckpoint& saved,
                                  const ProgressFn& progress, const RunControl* control) {
  const ProgressFn say = sayer(progress);
  DepositedBed bed = build_bed(spec, saved.identity.seed, say);
  bed.system.restore(saved.dem);
  CompressionRun& run = bed.run;
  run.bed = saved.bed;
  run.initial_height = saved.initial_height;
  run.seating_z = saved.cursor.seating_z;
  run.curve = saved.curve;
  run.snapshots = saved.snapshots;
  run.tracked = saved.tracked;
  run.trajectory = saved.trajectory;
  run.tracked_max_speed = saved.tracked_max_speed;
  run.animation = saved.animation;
  run.warnings = saved.warnings;
  RunCursor cursor = saved.cursor;
  say(fmt("resumed at step %.0f, t = %.4f s", double(bed.system.step_count()), bed.system.time()));
  Checkpointer ck(control, spec.checkpoint, bed.system.step_count());
  if (cursor.phase == RunCursor::Phase::kDeposition) {
    settle(bed, spec, say, ck, cursor);
    return load(std::move(bed), spec, say, ck, cursor, false);
  }
  return load(std::move(bed), spec, say, ck, cursor, true);
}

}  // namespace pipelines

#include "pipelines/repose/repose_spec.hpp"

namespace pipelines {

void validate(const ReposeSpec& s) {
  validate(static_cast<const SampleSpec&>(s));
  const CylinderSpec& c = s.cylinder;
  require(c.diameter > 0, "cylinder.diameter", "must be > 0");
  require(c.height > 0, "cylinder.height", "must be > 0");
  require(c.lift_speed > 0, "cylinder.lift_speed", "must be > 0 (upward)");
  validate_fit(s.factory, c.diameter, "cylinder.diameter");
  const PlateSpec& p = s.plate;
  require(p.sphere_diameter >= 0, "plate.sphere_diameter", "must be >= 0 (0 = automatic)");
  require(p.diameter == 0 || p.diameter > c.diameter, "plate.diameter",
          "must be larger than cylinder.diameter (0 = 3 x cylinder.diameter)");
  require(p.diameter == 0 || p.sphere_diameter == 0 || p.diameter > 2 * p.sphere_diameter,
          "plate.diameter", "must hold more than one sphere of plate.sphere_diameter");
  validate(s.deposition);
  const RestSpec& r = s.rest;
  require(r.settle_speed > 0, "rest.settle_speed", "must be > 0");
  require(r.check_interval > 0, "rest.check_interval", "must be > 0");
  require(r.max_time > 0, "rest.max_time", "must be > 0");
  require(r.min_time >= 0 && r.min_time < r.max_time, "rest.min_time",
          "must be >= 0 and below rest.max_time");
  const AngleSpec& a = s.angle;
  require(a.sectors >= 2 && a.sectors <= 72 && a.sectors % 2 == 0, "angle.sectors",
          "expected an even number in 2..72 (sectors k and k + N/2 are the two sides of a "
          "section)");
  require(a.bin_width >= 0, "angle.bin_width", "must be >= 0 (0 = automatic)");
  require(a.flank_low >= 0 && a.flank_low < a.flank_high, "angle.flank_low",
          "must be >= 0 and below angle.flank_high");
  require(a.flank_high <= 1, "angle.flank_high", "must be <= 1 (a fraction of the heap height)");
}

ReposeSpec read_repose_spec(const Config& cfg) {
  // Every default lives in the structs (repose_spec.hpp, sample_spec.hpp): the reader falls
  // back to the value already there.
  ReposeSpec s;
  static_cast<SampleSpec&>(s) = read_sample_spec(cfg);
  auto material = [&](const std::string& key, const std::string& fallback) {
    try {
      return s.materials.index(cfg.string_or(key, fallback));
    } catch (const std::invalid_argument& e) {
      cfg.fail(key, e.what());
    }
  };
  CylinderSpec& c = s.cylinder;
  c.diameter = cfg.number_or("cylinder.diameter", Unit::kLength, c.diameter);
  c.height = cfg.number_or("cylinder.height", Unit::kLength, c.height);
  c.lift_speed = cfg.number_or("cylinder.lift_speed", Unit::kVelocity, c.lift_speed);
  c.material_name = cfg.string_or("cylinder.material", c.material_name);
  c.material = material("cylinder.material", c.material_name);
  PlateSpec& p = s.plate;
  p.sphere_diameter = cfg.number_or("plate.sphere_diameter", Unit::kLength, p.sphere_diameter);
  p.diameter = cfg.number_or("plate.diameter", Unit::kLength, p.diameter);
  p.material_name = cfg.string_or("plate.material", s.particle_material_name);
  p.material = material("plate.material", p.material_name);
  s.deposition = read_deposition_spec(cfg);
  RestSpec& r = s.rest;
  r.settle_speed = cfg.number_or("rest.settle_speed", Unit::kVelocity, r.settle_speed);
  r.check_interval = cfg.number_or("rest.check_interval", Unit::kTime, r.check_interval);
  r.min_time = cfg.number_or("rest.min_time", Unit::kTime, r.min_time);
  r.max_time = cfg.number_or("rest.max_time", Unit::kTime, r.max_time);
  AngleSpec& a = s.angle;
  a.sectors = static_cast<int>(cfg.integer_or("angle.sectors", a.sectors));
  a.bin_width = cfg.number_or("angle.bin_width", Unit::kLength, a.bin_width);
  a.flank_low = cfg.number_or("angle.flank_low", Unit::kNone, a.flank_low);
  a.flank_high = cfg.number_or("angle.flank_high", Unit::kNone, a.flank_high);
  s.output.plots = cfg.boolean_or("output.plots", s.output.plots);
  s.output.vtk = cfg.boolean_or("output.vtk", s.output.vtk);
  try {
    validate(s);
  } catch (const SpecError& e) {
    fail_spec(cfg, e);
  }
  cfg.check_unused();
  return s;
}

}  // namespace pipelines

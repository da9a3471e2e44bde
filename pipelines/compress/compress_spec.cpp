#include "pipelines/compress/compress_spec.hpp"

#include <algorithm>
#include <filesystem>

namespace pipelines {

void validate(const CompressSpec& s) {
  validate(static_cast<const SampleSpec&>(s));

  // --- drum -----------------------------------------------------------------------------
  require(s.drum.diameter > 0, "drum.diameter", "must be > 0");
  require(s.drum.height > 0, "drum.height", "must be > 0");
  validate_fit(s.factory, s.drum.diameter, "drum.diameter");

  // --- deposition and loading -----------------------------------------------------------
  validate(s.deposition);
  const LoadingSpec& l = s.loading;
  require(l.rate > 0, "compression.rate", "must be > 0");
  require(l.platen_diameter >= 0 && l.platen_diameter <= s.drum.diameter,
          "compression.platen_diameter",
          "must be in (0, drum.diameter] (0 or absent = the drum's diameter)");
  if (l.control == LoadControl::kDisplacement) {
    require(l.seating_stress > 0 && l.seating_stress < l.target_stress,
            "compression.seating_stress", "must be > 0 and below compression.target_stress");
    require(l.target_stress > 0, "compression.target_stress", "must be > 0");
    require(l.program.empty(), "compression.program",
            "a stress program needs compression.control = \"stress\"");
  } else {
    require(!l.program.empty(), "compression.program",
            "compression.control = \"stress\" needs at least one [[compression.program]] step "
            "(stress, hold)");
    for (std::size_t k = 0; k < l.program.size(); ++k) {
      const StressStep& st = l.program[k];
      const std::string key = "compression.program." + std::to_string(k);
      require(std::isfinite(st.stress) && st.stress > 0, key + ".stress", "must be > 0");
      require(k > 0 || st.stress > l.seating_stress, key + ".stress",
              "must be above compression.seating_stress (the program starts there)");
      require(k == 0 || st.stress > l.program[k - 1].stress, key + ".stress",
              "must be above the previous step's stress (steps are ascending; no unloading)");
      require(std::isfinite(st.hold) && st.hold > 0, key + ".hold", "must be > 0");
      require(std::isfinite(st.ramp_time) && st.ramp_time >= 0, key + ".ramp_time",
              "must be >= 0 (0 or absent = a jump)");
    }
    require(l.seating_stress > 0, "compression.seating_stress", "must be > 0");
    require(std::isfinite(l.servo_max_speed) && l.servo_max_speed >= 0,
            "compression.servo_max_speed", "must be > 0 (0 or absent = compression.rate)");
    require(l.servo_relaxation > 0 && l.servo_relaxation <= 1, "compression.servo_relaxation",
            "expected a value in (0, 1]");
  }
  {
    const double first =
        l.control == LoadControl::kStress ? l.program.front().stress : l.target_stress;
    require(std::isfinite(l.level_stress) && l.level_stress >= 0 && l.level_stress < first,
            "compression.level_stress",
            "must be >= 0 (0 or absent = no levelling) and below the target stress");
    require(std::isfinite(l.level_speed) && l.level_speed >= 0, "compression.level_speed",
            "must be > 0 (0 or absent = compression.rate)");
  }
  require(l.max_strain > 0 && l.max_strain < 1, "compression.max_strain",
          "expected a value in (0, 1)");
  require(l.record_strain > 0, "compression.record_strain", "must be > 0");
  require(l.snapshot_strain > 0, "compression.snapshot_strain", "must be > 0");

  // --- analysis and checkpoints ---------------------------------------------------------
  const AnalysisSpec& a = s.analysis;
  for (double v : a.stresses) require(v > 0, "analysis.stresses", "stresses must be > 0");
  for (std::size_t k = 0; k < a.moduli_breaks.size(); ++k)
    require(a.moduli_breaks[k] > 0 && (k == 0 || a.moduli_breaks[k] > a.moduli_breaks[k - 1]),
            "analysis.moduli_breaks", "expected ascending stresses > 0");
  require(a.typical_points >= 1 && a.typical_points <= 10, "analysis.typical_points",
          "expected 1..10");
  require(a.strong_fraction > 0 && a.strong_fraction < 1, "analysis.strong_fraction",
          "expected (0, 1)");
  require(a.section_thickness >= 0, "analysis.section_thickness", "must be >= 0 (0 = automatic)");
  require(a.height_bins >= 1 && a.height_bins <= 100, "analysis.height_bins", "expected 1..100");
  require(a.trajectory_particles >= 0 && a.trajectory_particles <= 100000,
          "analysis.trajectory_particles", "expected 0..100000 (0 = no trajectories)");
  require(a.trajectory_interval_steps >= 1, "analysis.trajectory_interval_steps",
          "expected an integer >= 1");
  require(s.checkpoint.wall_interval >= 0, "checkpoint.wall_interval",
          "must be >= 0 (0 = no periodic checkpoints)");
  require(s.checkpoint.step_interval >= 0, "checkpoint.step_interval",
          "must be >= 0 (0 = no step-based checkpoints)");
}

CompressSpec read_compress_spec(const Config& cfg) {
  // Every default lives in the structs (compress_spec.hpp, sample_spec.hpp,
  // particle_factory.hpp): the reader falls back to the value already there.
  CompressSpec s;
  static_cast<SampleSpec&>(s) = read_sample_spec(cfg);
  try {
    s.wall_material = s.materials.index(cfg.string_or("drum.material", s.wall_material_name));
  } catch (const std::invalid_argument& e) {
    cfg.fail("drum.material", e.what());
  }

  // --- drum, deposition, loading --------------------------------------------------------
  s.drum.diameter = cfg.number_or("drum.diameter", Unit::kLength, s.drum.diameter);
  s.drum.height = cfg.number_or("drum.height", Unit::kLength, s.drum.height);
  s.deposition = read_deposition_spec(cfg);
  LoadingSpec& l = s.loading;
  const std::string control = cfg.string_or("compression.control", "displacement");
  if (control == "displacement")
    l.control = LoadControl::kDisplacement;
  else if (control == "stress")
    l.control = LoadControl::kStress;
  else
    cfg.fail("compression.control", "expected \"displacement\" (default) or \"stress\"");
  const bool stress_control = l.control == LoadControl::kStress;
  // Keys of the other control are refused, not ignored (a program under displacement control
  // or a target_stress under stress control would silently do nothing).
  for (const char* key :
       {"compression.program", "compression.servo_max_speed", "compression.servo_relaxation"})
    if (!stress_control && cfg.has(key))
      cfg.fail(key, "only with compression.control = \"stress\"");
  if (stress_control && cfg.has("compression.target_stress"))
    cfg.fail("compression.target_stress",
             "not used under compression.control = \"stress\": the [[compression.program]] "
             "steps set the stresses");
  const std::size_t n_steps = cfg.array_size("compression.program");
  if (cfg.has("compression.program") && n_steps == 0)
    cfg.fail("compression.program", "expected a list of steps {stress, hold[, ramp_time]}");
  for (std::size_t k = 0; k < n_steps; ++k) {
    const std::string pk = "compression.program." + std::to_string(k);
    StressStep st;
    st.stress = cfg.number(pk + ".stress", Unit::kPressure);
    st.hold = cfg.number(pk + ".hold", Unit::kTime);
    st.ramp_time = cfg.number_or(pk + ".ramp_time", Unit::kTime, 0.0);
    l.program.push_back(st);
  }
  l.servo_max_speed =
      cfg.number_or("compression.servo_max_speed", Unit::kVelocity, l.servo_max_speed);
  l.servo_relaxation =
      cfg.number_or("compression.servo_relaxation", Unit::kNone, l.servo_relaxation);
  l.rate = cfg.number_or("compression.rate", Unit::kVelocity, l.rate);
  l.platen_diameter =
      cfg.number_or("compression.platen_diameter", Unit::kLength, l.platen_diameter);
  l.seating_stress = cfg.number_or("compression.seating_stress", Unit::kPressure, l.seating_stress);
  l.target_stress = cfg.number_or("compression.target_stress", Unit::kPressure, l.target_stress);
  l.level_stress = cfg.number_or("compression.level_stress", Unit::kPressure, l.level_stress);
  l.level_speed = cfg.number_or("compression.level_speed", Unit::kVelocity, l.level_speed);
  l.max_strain = cfg.number_or("compression.max_strain", Unit::kNone, l.max_strain);
  l.record_strain = cfg.number_or("compression.record_strain", Unit::kNone, l.record_strain);
  l.snapshot_strain = cfg.number_or("compression.snapshot_strain", Unit::kNone, l.snapshot_strain);

  // --- analysis, output, checkpoints ----------------------------------------------------
  AnalysisSpec& a = s.analysis;
  if (cfg.has("analysis.stresses")) a.stresses = cfg.numbers("analysis.stresses", Unit::kPressure);
  std::sort(a.stresses.begin(), a.stresses.end());
  if (cfg.has("analysis.moduli_breaks"))
    a.moduli_breaks = cfg.numbers("analysis.moduli_breaks", Unit::kPressure);
  a.typical_points = static_cast<int>(cfg.integer_or("analysis.typical_points", a.typical_points));
  if (cfg.has("analysis.experimental")) {
    a.experimental = cfg.path("analysis.experimental");
    if (!std::filesystem::exists(a.experimental))
      cfg.fail("analysis.experimental", "file not found: " + a.experimental.string());
  }
  a.strong_fraction = cfg.number_or("analysis.strong_fraction", Unit::kNone, a.strong_fraction);
  a.section_thickness =
      cfg.number_or("analysis.section_thickness", Unit::kLength, a.section_thickness);
  a.height_bins = static_cast<int>(cfg.integer_or("analysis.height_bins", a.height_bins));
  a.compare_study = cfg.boolean_or("analysis.compare_study", a.compare_study);
  // Read as long and checked before the narrowing, so 1e10 is refused rather than wrapped.
  const long tracked = cfg.integer_or("analysis.trajectory_particles", a.trajectory_particles);
  if (tracked < 0 || tracked > 100000)
    cfg.fail("analysis.trajectory_particles", "expected 0..100000 (0 = no trajectories)");
  a.trajectory_particles = static_cast<int>(tracked);
  a.trajectory_interval_steps =
      cfg.integer_or("analysis.trajectory_interval_steps", a.trajectory_interval_steps);
  s.output.plots = cfg.boolean_or("output.plots", s.output.plots);
  s.output.vtk = cfg.boolean_or("output.vtk", s.output.vtk);
  s.output.vtk_contacts = cfg.boolean_or("output.vtk_contacts", s.output.vtk_contacts);
  s.output.vtk_animation_strain =
      cfg.number_or("output.vtk_animation_strain", Unit::kNone, s.output.vtk_animation_strain);
  if (!(s.output.vtk_animation_strain >= 0 && s.output.vtk_animation_strain < 1))
    cfg.fail("output.vtk_animation_strain", "must be in [0, 1) (0 = no loading animation)");
  CheckpointSpec& c = s.checkpoint;
  c.wall_interval = cfg.number_or("checkpoint.wall_interval", Unit::kTime, c.wall_interval);
  c.step_interval = cfg.integer_or("checkpoint.step_interval", c.step_interval);

  try {
    validate(s);
  } catch (const SpecError& e) {
    fail_spec(cfg, e);
  }
  cfg.check_unused();
  return s;
}

}  // namespace pipelines

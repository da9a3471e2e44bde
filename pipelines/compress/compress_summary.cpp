#include "pipelines/compress/compress_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "pipelines/compress/study.hpp"

namespace pipelines {
namespace {

using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double get_num(const json& j) { return j.is_null() ? kNaN : j.get<double>(); }
double get_num(const json& j, const char* key) { return get_num(j.at(key)); }

json thirds(const Thirds& v) { return {{"lower", v[0]}, {"middle", v[1]}, {"upper", v[2]}}; }
json thirds(const std::array<long, 3>& v) {
  return {{"lower", v[0]}, {"middle", v[1]}, {"upper", v[2]}};
}
template <class T>
std::array<T, 3> get_thirds(const json& j) {
  return {j.at("lower").get<T>(), j.at("middle").get<T>(), j.at("upper").get<T>()};
}

std::string strain_at_key(double stress_MPa) {
  char key[32];
  std::snprintf(key, sizeof key, "%g_MPa", stress_MPa);
  return key;
}

}  // namespace

double CompressSummary::strain_at_MPa(double stress_MPa) const {
  for (const SummaryStrainAt& s : strain_at)
    if (s.stress_MPa == stress_MPa) return s.strain;
  return kNaN;
}

namespace {

/// states, Table 4 and motion from the micro analysis.
void add_micro(const std::vector<MicroState>& micro, const std::vector<MotionStats>& motion,
               CompressSummary& s) {
  for (const MicroState& m : micro) {
    SummaryState st;
    st.state = m.label;
    st.strain = m.strain;
    st.stress_MPa = m.stress * 1e-6;
    st.height_mm = m.height * 1e3;
    st.force_chains = m.chains;
    st.strong_chains = m.strong;
    st.weak_chains = m.weak;
    st.particle_pairs = m.pairs;
    st.strong_chains_mean = m.strong_mean;
    st.weak_chains_mean = m.weak_mean;
    st.strong_fraction = m.chains ? double(m.strong) / m.chains : 0.0;
    st.max_contact_force_N = m.max_force;
    st.max_wall_contact_force_N = m.max_wall_force;
    st.mean_contact_force_N = m.mean_force;
    st.coordination_number = m.coordination;
    for (int k = 0; k < 3; ++k) {
      st.chains_by_third[k] = m.chains_by_third[k];
      st.strong_by_third[k] = m.strong_by_third[k];
      st.max_force_by_third_N[k] = m.max_force_by_third[k];
    }
    st.resultant_mean_N = m.resultant_mean;
    st.resultant_mean_abs_cos_to_vertical = m.resultant_mean_abs_cos;
    st.resultant_mostly_vertical_fraction = m.resultant_vertical_fraction;
    st.resultant_radially_outward_fraction = m.resultant_outward_fraction;
    st.porosity_by_height = m.porosity_by_height;
    st.particles_in_contact = m.particles_in_contact;
    st.particle_vector_sum_max_N = m.particle_resultant_max;
    st.particle_vector_sum_mean_N = m.particle_resultant_mean;
    st.particle_magnitude_sum_max_N = m.particle_magnitude_sum_max;
    st.particle_magnitude_sum_mean_N = m.particle_magnitude_sum_mean;
    s.states.push_back(st);
  }
  bool any_stress_state = false;
  for (const MicroState& m : micro) any_stress_state |= m.label.rfind("stress ", 0) == 0;
  for (const MicroState& m : micro)
    if (any_stress_state ? m.label.rfind("stress ", 0) == 0 : m.label.size() == 1)
      s.table4.push_back({m.label, m.stress * 1e-6, m.strain, m.chains, m.pairs, m.max_force,
                          m.strong, m.weak, m.strong_mean, m.weak_mean, m.mean_force});
  for (const MotionStats& m : motion) {
    SummaryMotion x;
    x.from = m.from;
    x.to = m.to;
    for (int k = 0; k < 3; ++k) {
      x.max_displacement_mm[k] = m.max_displacement[k] * 1e3;
      x.mean_displacement_mm[k] = m.mean_displacement[k] * 1e3;
      x.mean_vertical_displacement_mm[k] = m.mean_vertical_displacement[k] * 1e3;
      x.max_rotation_deg[k] = m.max_rotation[k] * 180 / M_PI;
      x.mean_angular_speed_rad_s[k] = m.mean_angular_speed[k];
    }
    s.motion.push_back(x);
  }
}

}  // namespace

CompressSummary make_compress_summary(const CompressSpec& spec, const CompressionRun& run,
                                      const MacroAnalysis& macro,
                                      const std::vector<MicroState>& micro,
                                      const std::vector<MotionStats>& motion,
                                      const std::string& config_name) {
  CompressSummary s;
  s.config = config_name;
  const ParticleSet& ps = run.particles;
  s.sample.particles = ps.particles.size();
  s.sample.spheres = ps.n_spheres;
  s.sample.sphere_particles = ps.n_sphere_particles;
  s.sample.mass_kg = ps.mass;
  s.sample.solid_volume_m3 = ps.volume;
  s.sample.mean_size_mm = run.mean_size * 1e3;
  s.sample.largest_length_mm = ps.largest_length * 1e3;
  for (int k = 0; k < core::kNumShapeClasses; ++k) s.sample.shape_count[k] = ps.shape_count[k];
  for (const ClassStats& c : ps.classes)
    s.sample.classes.push_back({{c.lower * 1e3, c.upper * 1e3},
                                c.table_percent,
                                c.target_mass,
                                c.mass,
                                100.0 * c.mass / ps.mass,
                                c.count});
  for (const CellStats& c : ps.cells)
    s.sample.cells.push_back({{c.lower * 1e3, c.upper * 1e3},
                              core::to_string(c.shape),
                              c.target_ratio,
                              c.count,
                              c.mass,
                              c.templates,
                              c.source,
                              c.fallback});

  s.bed = {run.bed.height * 1e3,
           "mean over 10x10 columns (inside 0.8 R) of the highest sphere top; H0, strain, porosity "
           "and dry density all use it",
           run.bed.top_max * 1e3,
           run.bed.porosity,
           run.bed.dry_density,
           run.bed.time,
           run.bed.steps,
           run.bed.wall_seconds,
           run.bed.rms_speed,
           run.bed_file,
           {run.bed.level_stress * 1e-3, run.bed.level_height_before * 1e3,
            run.bed.level_top_max_before * 1e3, run.bed.level_platen_z * 1e3, run.bed.level_steps,
            run.bed.level_wall_seconds}};
  s.dem = {run.dt, run.rayleigh_time, run.dt / run.rayleigh_time, run.n_spheres, run.warnings};

  // Quasi-static checks over the loaded part (stress above 5 % of the final stress).
  double i_max = 0, ratio_max = 0, i_mean = 0;
  int n_q = 0;
  const double s_final = run.curve.back().stress;
  for (const CurvePoint& p : run.curve) {
    if (p.stress < 0.05 * s_final || !(p.elastic > 0)) continue;
    i_max = std::max(i_max, p.inertial_number);
    ratio_max = std::max(ratio_max, p.kinetic / p.elastic);
    i_mean += p.inertial_number;
    ++n_q;
  }
  SummaryLoading& l = s.loading;
  l.rate_m_s = spec.loading.rate;
  l.initial_height_mm = run.initial_height * 1e3;
  const bool stress_control = spec.loading.control == LoadControl::kStress;
  l.target_stress_MPa =
      (stress_control ? spec.loading.program.back().stress : spec.loading.target_stress) * 1e-6;
  l.target_reached = run.target_reached;
  l.stop_reason = run.stop_reason;
  l.final_stress_MPa = s_final * 1e-6;
  l.final_strain = run.curve.back().strain;
  l.final_porosity = run.curve.back().porosity;
  l.final_floor_stress_MPa = run.curve.back().stress_bottom * 1e-6;
  l.final_dry_density_kg_m3 =
      run.curve.back().height > 0 ? ps.mass / (run.area * run.curve.back().height) : kNaN;
  l.platen_diameter_mm = 2 * run.platen_radius * 1e3;
  l.stress_rule =
      run.platen_radius < run.drum_radius
          ? "platen (indenter) force / platen area; floor stress = floor force / drum area"
          : "platen force / drum area; floor stress = floor force / drum area";
  l.seating_stress_kPa = spec.loading.seating_stress * 1e-3;
  l.approach_mm = (run.bed.top_max - run.seating_z) * 1e3;
  l.seated_above_mean_mm = (run.seating_z - run.bed.height) * 1e3;
  l.steps = run.loading_steps;
  l.wall_s = run.loading_wall_seconds;
  l.quasi_static = {"rows with stress > 5 % of the final stress", i_max, n_q ? i_mean / n_q : 0.0,
                    ratio_max};
  for (const StressDrop& d : macro.drops) {
    SummaryStressDrop x;
    x.strain = {d.strain_peak, d.strain_low};
    x.stress_MPa = {d.stress_peak * 1e-6, d.stress_low * 1e-6};
    x.floor_stress_MPa = {d.floor_stress_peak * 1e-6, d.floor_stress_low * 1e-6};
    x.elastic_J = {d.elastic_peak, d.elastic_low};
    x.kinetic_J_peak = d.kinetic_peak;
    x.kinetic_J_max = d.kinetic_max;
    x.reading = stress_drop_reading(d);
    l.stress_drops.push_back(x);
  }

  for (const ModulusInterval& m : macro.moduli)
    s.moduli.push_back(
        {{m.stress_lo * 1e-6, m.stress_hi * 1e-6}, {m.strain_lo, m.strain_hi}, m.modulus * 1e-6});
  for (double st : {1e6, 2e6, 4e6})
    s.strain_at.push_back({st * 1e-6, strain_at_stress(run.curve, st)});
  for (const TypicalPoint& t : macro.typical)
    s.typical_points.push_back({t.name, t.strain, t.stress * 1e-6});
  if (macro.experiment) {
    const ExperimentComparison& e = *macro.experiment;
    SummaryExperiment x;
    x.file = spec.analysis.experimental.string();
    x.relative_error_max = e.max_error;
    x.relative_error_mean = e.mean_error;
    for (std::size_t k = 0; k < e.stress.size(); ++k)
      x.points.push_back(
          {e.stress[k] * 1e-6, e.strain_measured[k], e.strain_simulated[k], e.relative_error[k]});
    s.experiment = x;
  }
  if (stress_control) {
    const LoadingSpec& L = spec.loading;
    SummaryStressControl c;
    c.servo_max_speed_m_s = L.servo_max_speed > 0 ? L.servo_max_speed : L.rate;
    c.servo_relaxation = L.servo_relaxation;
    c.settle_band_percent = 100 * kSettleBand;
    c.rest_fraction = kRestFraction;
    for (const HoldStats& h : hold_statistics(L.program, run.curve))
      c.holds.push_back({h.step, h.target * 1e-6, h.hold, h.mean_stress * 1e-6, h.error_percent,
                         h.overshoot_percent, h.settling_time, h.strain_settled, h.strain_end,
                         h.creep_strain, h.rows, h.complete});
    s.stress_control = c;
  }
  add_micro(micro, motion, s);
  if (!run.tracked.empty() && !run.trajectory.empty()) {
    SummaryMotionRange r;
    r.rule =
        "tracked particles (analysis.trajectory_particles of the section |y| < slab/2, spread "
        "over the bed height) from seating to the final state; thirds of H0 by initial height; "
        "displacement = |p_final - p_initial|";
    r.file = "trajectories.csv";
    r.particles = static_cast<long>(run.tracked.size());
    r.interval_steps = run.trajectory_interval;
    r.interval_s = run.trajectory_interval * run.dt;
    r.samples_per_particle = static_cast<long>(run.trajectory.size() / run.tracked.size());
    const TrackedMotion t = tracked_motion(run.trajectory, run.initial_height);
    // Every particle, initial to final state, by the same rule.
    std::vector<TrajectorySample> ends;
    const StateSnapshot &a = run.snapshots.front(), &b = run.snapshots.back();
    for (std::size_t k = 0; k < a.body_pos.size(); ++k) {
      ends.push_back({a.step, a.time, a.strain, std::int32_t(k), a.body_pos[k], {}, 0});
      ends.push_back({b.step, b.time, b.strain, std::int32_t(k), b.body_pos[k], {}, 0});
    }
    const TrackedMotion all = tracked_motion(ends, run.initial_height);
    for (int k = 0; k < 3; ++k) {
      r.count[k] = t.count[k];
      r.max_displacement_mm[k] = t.max_displacement[k] * 1e3;
      r.mean_displacement_mm[k] = t.mean_displacement[k] * 1e3;
      r.mean_vertical_displacement_mm[k] = t.mean_vertical_displacement[k] * 1e3;
      r.all_max_displacement_mm[k] = all.max_displacement[k] * 1e3;
      r.all_mean_displacement_mm[k] = all.mean_displacement[k] * 1e3;
    }
    s.motion_range = r;
  }
  if (spec.analysis.compare_study) s.study = compare_with_study(s, run);
  return s;
}

SummaryStudy compare_with_study(const CompressSummary& s, const CompressionRun& run) {
  const StudyReference& ref = source_study();
  SummaryStudy c;
  c.source = ref.source;
  c.denominator = "the study's strain: E_R = |strain - strain_study| / strain_study";
  double sum = 0, max = 0;
  int n = 0;
  for (const StudyPoint& p : ref.strain) {
    const double e = strain_at_stress(run.curve, p.stress);
    const double er = std::abs(e - p.value) / p.value;
    c.points.push_back({p.stress * 1e-6, p.value, e, er});
    if (std::isfinite(er)) {
      sum += er;
      max = std::max(max, er);
      ++n;
    }
  }
  c.mean_E_R = n ? sum / n : kNaN;
  c.max_E_R = n ? max : kNaN;
  c.study_own_mean_E_R = ref.own_mean_error;
  c.study_own_max_E_R = ref.own_max_error;
  // Ours at a study stress: the analysed state "stress X MPa" (analysis.stresses).
  auto state_at = [&](double stress) -> const SummaryState* {
    char label[48];
    std::snprintf(label, sizeof label, "stress %g MPa", stress * 1e-6);
    for (const SummaryState& st : s.states)
      if (st.state == label) return &st;
    return nullptr;
  };
  for (const StudyPoint& p : ref.contacts) {
    const SummaryState* st = state_at(p.stress);
    c.contacts.push_back({p.stress * 1e-6, p.value, st ? double(st->force_chains) : kNaN});
  }
  for (const StudyPoint& p : ref.max_force) {
    const SummaryState* st = state_at(p.stress);
    c.max_contact_force_N.push_back(
        {p.stress * 1e-6, p.value, st ? st->max_contact_force_N : kNaN});
  }
  for (const StudyPoint& p : ref.particle_force) {
    const SummaryState* st = state_at(p.stress);
    c.particle_force_N.push_back({p.stress * 1e-6, p.value,
                                  st ? st->particle_magnitude_sum_max_N : kNaN,
                                  st ? st->particle_vector_sum_max_N : kNaN});
  }
  c.motion_upper_study_mm = ref.motion_upper * 1e3;
  c.motion_lower_study_mm = ref.motion_lower * 1e3;
  const bool tracked = s.motion_range.has_value();
  c.motion_upper_mm =
      tracked && s.motion_range->count[2] ? s.motion_range->max_displacement_mm[2] : kNaN;
  c.motion_lower_mm =
      tracked && s.motion_range->count[0] ? s.motion_range->max_displacement_mm[0] : kNaN;
  c.porosity_bed = s.bed.porosity;
  c.porosity_final = s.loading.final_porosity;
  return c;
}

namespace {

/// config, sample, bed, dem, loading.
void head_to_json(const CompressSummary& s, json& j) {
  j["config"] = s.config;
  const SummarySample& sa = s.sample;
  j["sample"] = {{"particles", sa.particles},       {"spheres", sa.spheres},
                 {"mass_kg", sa.mass_kg},           {"solid_volume_m3", sa.solid_volume_m3},
                 {"mean_size_mm", sa.mean_size_mm}, {"largest_length_mm", sa.largest_length_mm}};
  j["sample"]["sphere_particles"] = sa.sphere_particles;
  for (int k = 0; k < core::kNumShapeClasses; ++k)
    j["sample"]["shape_count"][std::string(core::shape_name(core::ShapeClass(k)))] =
        sa.shape_count[k];
  for (const SummaryClass& c : sa.classes)
    j["sample"]["classes"].push_back({{"resolved_mm", c.resolved_mm},
                                      {"table_percent", c.table_percent},
                                      {"target_kg", c.target_kg},
                                      {"mass_kg", c.mass_kg},
                                      {"percent", c.percent},
                                      {"count", c.count}});
  // Per (sieve class, shape class): target ratio, what was drawn, from which templates, and
  // any fallback taken (particle_factory.hpp).
  j["sample"]["cells"] = json::array();
  for (const SummaryCell& c : sa.cells) {
    json t = json::array();
    for (const auto& [name, n] : c.templates) t.push_back({{"name", name}, {"count", n}});
    j["sample"]["cells"].push_back({{"sieve_mm", c.sieve_mm},
                                    {"shape", c.shape},
                                    {"target_ratio", c.target_ratio},
                                    {"count", c.count},
                                    {"mass_kg", c.mass_kg},
                                    {"templates", t},
                                    {"source", c.source},
                                    {"fallback", c.fallback}});
  }
  const SummaryBed& b = s.bed;
  j["bed"] = {{"height_mm", b.height_mm},
              {"height_rule", b.height_rule},
              {"top_max_mm", b.top_max_mm},
              {"porosity", b.porosity},
              {"dry_density_kg_m3", b.dry_density_kg_m3},
              {"deposition_time_s", b.deposition_time_s},
              {"deposition_steps", b.deposition_steps},
              {"deposition_wall_s", b.deposition_wall_s},
              {"final_rms_speed_m_s", b.final_rms_speed_m_s}};
  if (!b.from_bed.empty()) j["bed"]["from_bed"] = b.from_bed;
  if (const SummaryLevelling& v = b.levelling; v.stress_kPa > 0)
    j["bed"]["levelling"] = {
        {"rule",
         "a platen of the drum's diameter came down from the highest top until its stress (force "
         "/ drum area) held stress_kPa, was lifted off and the bed settled again; height_mm, "
         "top_max_mm and porosity are the levelled bed's"},
        {"stress_kPa", v.stress_kPa},
        {"height_before_mm", v.height_before_mm},
        {"top_max_before_mm", v.top_max_before_mm},
        {"platen_mm", v.platen_mm},
        {"steps", v.steps},
        {"wall_s", v.wall_s}};
  j["dem"] = {{"dt_s", s.dem.dt_s},
              {"rayleigh_time_min_s", s.dem.rayleigh_time_min_s},
              {"dt_over_rayleigh", s.dem.dt_over_rayleigh},
              {"spheres", s.dem.spheres},
              {"warnings", s.dem.warnings}};
  const SummaryLoading& l = s.loading;
  j["loading"] = {{"rate_m_s", l.rate_m_s},
                  {"initial_height_mm", l.initial_height_mm},
                  {"target_stress_MPa", l.target_stress_MPa},
                  {"target_reached", l.target_reached},
                  {"stop_reason", l.stop_reason},
                  {"final_stress_MPa", l.final_stress_MPa},
                  {"final_strain", l.final_strain},
                  {"final_porosity", l.final_porosity},
                  {"final_floor_stress_MPa", l.final_floor_stress_MPa},
                  {"final_dry_density_kg_m3", l.final_dry_density_kg_m3},
                  {"platen_diameter_mm", l.platen_diameter_mm},
                  {"stress_rule", l.stress_rule},
                  {"seating_stress_kPa", l.seating_stress_kPa},
                  {"approach_mm", l.approach_mm},
                  {"seated_above_mean_mm", l.seated_above_mean_mm},
                  {"steps", l.steps},
                  {"wall_s", l.wall_s},
                  {"quasi_static",
                   {{"rule", l.quasi_static.rule},
                    {"inertial_number_max", l.quasi_static.inertial_number_max},
                    {"inertial_number_mean", l.quasi_static.inertial_number_mean},
                    {"kinetic_elastic_ratio_max", l.quasi_static.kinetic_elastic_ratio_max}}}};
  j["loading"]["stress_drops"] = json::array();
  for (const SummaryStressDrop& d : l.stress_drops)
    j["loading"]["stress_drops"].push_back({{"strain", d.strain},
                                            {"stress_MPa", d.stress_MPa},
                                            {"floor_stress_MPa", d.floor_stress_MPa},
                                            {"elastic_J", d.elastic_J},
                                            {"kinetic_J_peak", d.kinetic_J_peak},
                                            {"kinetic_J_max", d.kinetic_J_max},
                                            {"reading", d.reading}});
}

/// moduli, strain_at, typical points, experiment, states, Table 4, motion.
void tables_to_json(const CompressSummary& s, json& j) {
  for (const SummaryModulus& m : s.moduli)
    j["moduli"].push_back({{"stress_MPa", m.stress_MPa},
                           {"strain", {num(m.strain[0]), num(m.strain[1])}},
                           {"modulus_MPa", num(m.modulus_MPa)}});
  for (const SummaryStrainAt& a : s.strain_at)
    j["strain_at"][strain_at_key(a.stress_MPa)] = num(a.strain);
  for (const SummaryTypicalPoint& t : s.typical_points)
    j["typical_points"].push_back(
        {{"name", t.name}, {"strain", t.strain}, {"stress_MPa", t.stress_MPa}});
  if (s.experiment) {
    const SummaryExperiment& e = *s.experiment;
    j["experiment"]["file"] = e.file;
    j["experiment"]["relative_error_max"] = num(e.relative_error_max);
    j["experiment"]["relative_error_mean"] = num(e.relative_error_mean);
    for (const SummaryExperimentPoint& p : e.points)
      j["experiment"]["points"].push_back({{"stress_MPa", p.stress_MPa},
                                           {"strain_measured", p.strain_measured},
                                           {"strain_simulated", p.strain_simulated},
                                           {"relative_error", p.relative_error}});
  }
  for (const SummaryState& m : s.states)
    j["states"].push_back({{"state", m.state},
                           {"strain", m.strain},
                           {"stress_MPa", m.stress_MPa},
                           {"height_mm", m.height_mm},
                           {"force_chains", m.force_chains},
                           {"strong_chains", m.strong_chains},
                           {"weak_chains", m.weak_chains},
                           {"particle_pairs", m.particle_pairs},
                           {"strong_chains_mean_split", m.strong_chains_mean},
                           {"weak_chains_mean_split", m.weak_chains_mean},
                           {"strong_fraction", m.strong_fraction},
                           {"max_contact_force_N", m.max_contact_force_N},
                           {"max_wall_contact_force_N", m.max_wall_contact_force_N},
                           {"mean_contact_force_N", m.mean_contact_force_N},
                           {"coordination_number", m.coordination_number},
                           {"chains_by_third", thirds(m.chains_by_third)},
                           {"strong_by_third", thirds(m.strong_by_third)},
                           {"max_force_by_third_N", thirds(m.max_force_by_third_N)},
                           {"resultant_force",
                            {{"mean_N", m.resultant_mean_N},
                             {"mean_abs_cos_to_vertical", m.resultant_mean_abs_cos_to_vertical},
                             {"mostly_vertical_fraction", m.resultant_mostly_vertical_fraction},
                             {"radially_outward_fraction", m.resultant_radially_outward_fraction}}},
                           {"porosity_by_height", m.porosity_by_height},
                           {"particle_force",
                            {{"particles_in_contact", m.particles_in_contact},
                             {"vector_sum_max_N", m.particle_vector_sum_max_N},
                             {"vector_sum_mean_N", m.particle_vector_sum_mean_N},
                             {"magnitude_sum_max_N", m.particle_magnitude_sum_max_N},
                             {"magnitude_sum_mean_N", m.particle_magnitude_sum_mean_N}}}});
  for (const SummaryTable4Row& r : s.table4)
    j["table4"].push_back({{"point", r.point},
                           {"stress_MPa", r.stress_MPa},
                           {"strain", r.strain},
                           {"contacts", r.contacts},
                           {"particle_pairs", r.particle_pairs},
                           {"max_contact_force_N", r.max_contact_force_N},
                           {"strong", r.strong},
                           {"weak", r.weak},
                           {"strong_mean_split", r.strong_mean},
                           {"weak_mean_split", r.weak_mean},
                           {"mean_contact_force_N", r.mean_contact_force_N}});
  for (const SummaryMotion& m : s.motion)
    j["motion"].push_back(
        {{"from", m.from},
         {"to", m.to},
         {"max_displacement_mm", thirds(m.max_displacement_mm)},
         {"mean_displacement_mm", thirds(m.mean_displacement_mm)},
         {"mean_vertical_displacement_mm", thirds(m.mean_vertical_displacement_mm)},
         {"max_rotation_deg", thirds(m.max_rotation_deg)},
         {"mean_angular_speed_rad_s", thirds(m.mean_angular_speed_rad_s)}});
  if (s.motion_range) {
    const SummaryMotionRange& r = *s.motion_range;
    j["motion_range"] = {{"rule", r.rule},
                         {"file", r.file},
                         {"tracked_particles", r.particles},
                         {"interval_steps", r.interval_steps},
                         {"interval_s", r.interval_s},
                         {"samples_per_particle", r.samples_per_particle},
                         {"count", thirds(r.count)},
                         {"max_displacement_mm", thirds(r.max_displacement_mm)},
                         {"mean_displacement_mm", thirds(r.mean_displacement_mm)},
                         {"mean_vertical_displacement_mm", thirds(r.mean_vertical_displacement_mm)},
                         {"all_particles",
                          {{"max_displacement_mm", thirds(r.all_max_displacement_mm)},
                           {"mean_displacement_mm", thirds(r.all_mean_displacement_mm)}}}};
  }
}

/// comparison.study and files.
void study_and_files_to_json(const CompressSummary& s, json& j) {
  if (s.stress_control) {
    const SummaryStressControl& c = *s.stress_control;
    json& o = j["stress_control"];
    o = {{"servo_max_speed_m_s", c.servo_max_speed_m_s},
         {"servo_relaxation", c.servo_relaxation},
         {"settle_band_percent", c.settle_band_percent},
         {"rest_fraction", c.rest_fraction},
         {"holds", json::array()}};
    for (const SummaryHold& h : c.holds)
      o["holds"].push_back({{"step", h.step},
                            {"target_MPa", h.target_MPa},
                            {"hold_s", h.hold_s},
                            {"mean_stress_MPa", num(h.mean_stress_MPa)},
                            {"error_percent", num(h.error_percent)},
                            {"overshoot_percent", num(h.overshoot_percent)},
                            {"settling_time_s", num(h.settling_time_s)},
                            {"strain_settled", num(h.strain_settled)},
                            {"strain_end", h.strain_end},
                            {"creep_strain", num(h.creep_strain)},
                            {"rows", h.rows},
                            {"complete", h.complete}});
  }
  if (s.study) {
    const SummaryStudy& c = *s.study;
    json& o = j["comparison"]["study"];
    o["source"] = c.source;
    o["denominator"] = c.denominator;
    for (const SummaryStudyPoint& p : c.points)
      o["points"].push_back({{"stress_MPa", p.stress_MPa},
                             {"strain_study", p.strain_study},
                             {"strain", num(p.strain)},
                             {"E_R", num(p.E_R)}});
    o["mean_E_R"] = num(c.mean_E_R);
    o["max_E_R"] = num(c.max_E_R);
    o["study_own_E_R"] = {{"mean", c.study_own_mean_E_R}, {"max", c.study_own_max_E_R}};
    for (const SummaryStudyValue& v : c.contacts)
      o["contacts"].push_back(
          {{"stress_MPa", v.stress_MPa}, {"study", v.study}, {"ours", num(v.ours)}});
    for (const SummaryStudyValue& v : c.max_contact_force_N)
      o["max_contact_force_N"].push_back(
          {{"stress_MPa", v.stress_MPa}, {"study", v.study}, {"ours", num(v.ours)}});
    for (const SummaryStudyParticleForce& v : c.particle_force_N)
      o["particle_force_N"].push_back({{"stress_MPa", v.stress_MPa},
                                       {"study", v.study},
                                       {"magnitude_sum_max", num(v.magnitude_sum_max)},
                                       {"vector_sum_max", num(v.vector_sum_max)}});
    o["motion_range_mm"] = {
        {"upper", {{"study", c.motion_upper_study_mm}, {"ours", num(c.motion_upper_mm)}}},
        {"lower", {{"study", c.motion_lower_study_mm}, {"ours", num(c.motion_lower_mm)}}}};
    o["porosity"] = {{"bed", c.porosity_bed}, {"final", c.porosity_final}, {"study", nullptr}};
  }
  if (s.plot_files) j["files"]["plots"] = *s.plot_files;
  if (s.vtk_files) j["files"]["vtk"] = *s.vtk_files;
}

void head_from_json(const json& j, CompressSummary& s) {
  s.config = j.at("config").get<std::string>();
  const json& sa = j.at("sample");
  s.sample.particles = sa.at("particles").get<std::uint64_t>();
  s.sample.spheres = sa.at("spheres").get<long>();
  s.sample.sphere_particles = sa.value("sphere_particles", 0L);
  s.sample.mass_kg = get_num(sa, "mass_kg");
  s.sample.solid_volume_m3 = get_num(sa, "solid_volume_m3");
  s.sample.mean_size_mm = get_num(sa, "mean_size_mm");
  s.sample.largest_length_mm = get_num(sa, "largest_length_mm");
  for (int k = 0; k < core::kNumShapeClasses; ++k)
    s.sample.shape_count[k] =
        sa.at("shape_count").at(std::string(core::shape_name(core::ShapeClass(k)))).get<int>();
  for (const json& c : sa.value("classes", json::array()))
    s.sample.classes.push_back({c.at("resolved_mm").get<std::array<double, 2>>(),
                                get_num(c, "table_percent"), get_num(c, "target_kg"),
                                get_num(c, "mass_kg"), get_num(c, "percent"),
                                c.at("count").get<int>()});
  for (const json& c : sa.value("cells", json::array())) {
    SummaryCell cell{c.at("sieve_mm").get<std::array<double, 2>>(),
                     c.at("shape").get<std::string>(),
                     get_num(c, "target_ratio"),
                     c.at("count").get<int>(),
                     get_num(c, "mass_kg"),
                     {},
                     c.value("source", ""),
                     c.value("fallback", "")};
    for (const json& t : c.value("templates", json::array()))
      cell.templates.emplace_back(t.at("name").get<std::string>(), t.at("count").get<int>());
    s.sample.cells.push_back(std::move(cell));
  }
  const json& b = j.at("bed");
  s.bed = {get_num(b, "height_mm"),
           b.at("height_rule").get<std::string>(),
           get_num(b, "top_max_mm"),
           get_num(b, "porosity"),
           get_num(b, "dry_density_kg_m3"),
           get_num(b, "deposition_time_s"),
           b.at("deposition_steps").get<long>(),
           get_num(b, "deposition_wall_s"),
           get_num(b, "final_rms_speed_m_s"),
           b.value("from_bed", ""),
           {}};
  if (b.contains("levelling")) {
    const json& v = b.at("levelling");
    s.bed.levelling = {get_num(v, "stress_kPa"),        get_num(v, "height_before_mm"),
                       get_num(v, "top_max_before_mm"), get_num(v, "platen_mm"),
                       v.at("steps").get<long>(),       get_num(v, "wall_s")};
  }
  const json& d = j.at("dem");
  s.dem = {get_num(d, "dt_s"), get_num(d, "rayleigh_time_min_s"), get_num(d, "dt_over_rayleigh"),
           d.at("spheres").get<long>(), d.at("warnings").get<std::vector<std::string>>()};
  const json& l = j.at("loading");
  SummaryLoading& sl = s.loading;
  sl.rate_m_s = get_num(l, "rate_m_s");
  sl.initial_height_mm = get_num(l, "initial_height_mm");
  sl.target_stress_MPa = get_num(l, "target_stress_MPa");
  sl.target_reached = l.at("target_reached").get<bool>();
  sl.stop_reason = l.at("stop_reason").get<std::string>();
  sl.final_stress_MPa = get_num(l, "final_stress_MPa");
  sl.final_strain = get_num(l, "final_strain");
  sl.final_porosity = get_num(l, "final_porosity");
  sl.final_floor_stress_MPa = get_num(l, "final_floor_stress_MPa");
  sl.final_dry_density_kg_m3 = get_num(l, "final_dry_density_kg_m3");
  sl.platen_diameter_mm = get_num(l, "platen_diameter_mm");
  sl.stress_rule = l.at("stress_rule").get<std::string>();
  sl.seating_stress_kPa = get_num(l, "seating_stress_kPa");
  sl.approach_mm = get_num(l, "approach_mm");
  sl.seated_above_mean_mm =
      l.contains("seated_above_mean_mm") ? get_num(l, "seated_above_mean_mm") : kNaN;
  sl.steps = l.at("steps").get<long>();
  sl.wall_s = get_num(l, "wall_s");
  const json& q = l.at("quasi_static");
  sl.quasi_static = {q.at("rule").get<std::string>(), get_num(q, "inertial_number_max"),
                     get_num(q, "inertial_number_mean"), get_num(q, "kinetic_elastic_ratio_max")};
  if (l.contains("stress_drops"))  // absent in summaries written before it existed
    for (const json& d : l.at("stress_drops")) {
      SummaryStressDrop x;
      x.strain = d.at("strain").get<std::array<double, 2>>();
      x.stress_MPa = d.at("stress_MPa").get<std::array<double, 2>>();
      x.floor_stress_MPa = d.at("floor_stress_MPa").get<std::array<double, 2>>();
      x.elastic_J = d.at("elastic_J").get<std::array<double, 2>>();
      x.kinetic_J_peak = get_num(d, "kinetic_J_peak");
      x.kinetic_J_max = get_num(d, "kinetic_J_max");
      x.reading = d.at("reading").get<std::string>();
      sl.stress_drops.push_back(x);
    }
}

void tables_from_json(const json& j, CompressSummary& s) {
  for (const json& m : j.value("moduli", json::array()))
    s.moduli.push_back({m.at("stress_MPa").get<std::array<double, 2>>(),
                        {get_num(m.at("strain")[0]), get_num(m.at("strain")[1])},
                        get_num(m, "modulus_MPa")});
  for (const auto& [key, v] : j.at("strain_at").items())
    s.strain_at.push_back({std::stod(key), get_num(v)});
  std::sort(s.strain_at.begin(), s.strain_at.end(),
            [](const SummaryStrainAt& a, const SummaryStrainAt& b) {
              return a.stress_MPa < b.stress_MPa;
            });
  for (const json& t : j.value("typical_points", json::array()))
    s.typical_points.push_back(
        {t.at("name").get<std::string>(), get_num(t, "strain"), get_num(t, "stress_MPa")});
  if (j.contains("experiment")) {
    const json& e = j.at("experiment");
    SummaryExperiment x;
    x.file = e.at("file").get<std::string>();
    x.relative_error_max = get_num(e, "relative_error_max");
    x.relative_error_mean = get_num(e, "relative_error_mean");
    for (const json& p : e.value("points", json::array()))
      x.points.push_back({get_num(p, "stress_MPa"), get_num(p, "strain_measured"),
                          get_num(p, "strain_simulated"), get_num(p, "relative_error")});
    s.experiment = x;
  }
  for (const json& m : j.value("states", json::array())) {
    SummaryState st;
    st.state = m.at("state").get<std::string>();
    st.strain = get_num(m, "strain");
    st.stress_MPa = get_num(m, "stress_MPa");
    st.height_mm = get_num(m, "height_mm");
    st.force_chains = m.at("force_chains").get<long>();
    st.strong_chains = m.at("strong_chains").get<long>();
    st.weak_chains = m.at("weak_chains").get<long>();
    st.particle_pairs = m.at("particle_pairs").get<long>();
    st.strong_chains_mean = m.at("strong_chains_mean_split").get<long>();
    st.weak_chains_mean = m.at("weak_chains_mean_split").get<long>();
    st.strong_fraction = get_num(m, "strong_fraction");
    st.max_contact_force_N = get_num(m, "max_contact_force_N");
    st.max_wall_contact_force_N = get_num(m, "max_wall_contact_force_N");
    st.mean_contact_force_N = get_num(m, "mean_contact_force_N");
    st.coordination_number = get_num(m, "coordination_number");
    st.chains_by_third = get_thirds<long>(m.at("chains_by_third"));
    st.strong_by_third = get_thirds<long>(m.at("strong_by_third"));
    st.max_force_by_third_N = get_thirds<double>(m.at("max_force_by_third_N"));
    const json& r = m.at("resultant_force");
    st.resultant_mean_N = get_num(r, "mean_N");
    st.resultant_mean_abs_cos_to_vertical = get_num(r, "mean_abs_cos_to_vertical");
    st.resultant_mostly_vertical_fraction = get_num(r, "mostly_vertical_fraction");
    st.resultant_radially_outward_fraction = get_num(r, "radially_outward_fraction");
    st.porosity_by_height = m.at("porosity_by_height").get<std::vector<double>>();
    const json& pf = m.at("particle_force");
    st.particles_in_contact = pf.at("particles_in_contact").get<long>();
    st.particle_vector_sum_max_N = get_num(pf, "vector_sum_max_N");
    st.particle_vector_sum_mean_N = get_num(pf, "vector_sum_mean_N");
    st.particle_magnitude_sum_max_N = get_num(pf, "magnitude_sum_max_N");
    st.particle_magnitude_sum_mean_N = get_num(pf, "magnitude_sum_mean_N");
    s.states.push_back(st);
  }
  for (const json& r : j.value("table4", json::array()))
    s.table4.push_back({r.at("point").get<std::string>(), get_num(r, "stress_MPa"),
                        get_num(r, "strain"), r.at("contacts").get<long>(),
                        r.at("particle_pairs").get<long>(), get_num(r, "max_contact_force_N"),
                        r.at("strong").get<long>(), r.at("weak").get<long>(),
                        r.at("strong_mean_split").get<long>(), r.at("weak_mean_split").get<long>(),
                        get_num(r, "mean_contact_force_N")});
  for (const json& m : j.value("motion", json::array()))
    s.motion.push_back({m.at("from").get<std::string>(), m.at("to").get<std::string>(),
                        get_thirds<double>(m.at("max_displacement_mm")),
                        get_thirds<double>(m.at("mean_displacement_mm")),
                        get_thirds<double>(m.at("mean_vertical_displacement_mm")),
                        get_thirds<double>(m.at("max_rotation_deg")),
                        get_thirds<double>(m.at("mean_angular_speed_rad_s"))});
  if (j.contains("motion_range")) {
    const json& m = j.at("motion_range");
    SummaryMotionRange r;
    r.rule = m.at("rule").get<std::string>();
    r.file = m.at("file").get<std::string>();
    r.particles = m.at("tracked_particles").get<long>();
    r.interval_steps = m.at("interval_steps").get<long>();
    r.interval_s = get_num(m, "interval_s");
    r.samples_per_particle = m.at("samples_per_particle").get<long>();
    r.count = get_thirds<long>(m.at("count"));
    r.max_displacement_mm = get_thirds<double>(m.at("max_displacement_mm"));
    r.mean_displacement_mm = get_thirds<double>(m.at("mean_displacement_mm"));
    r.mean_vertical_displacement_mm = get_thirds<double>(m.at("mean_vertical_displacement_mm"));
    r.all_max_displacement_mm = get_thirds<double>(m.at("all_particles").at("max_displacement_mm"));
    r.all_mean_displacement_mm =
        get_thirds<double>(m.at("all_particles").at("mean_displacement_mm"));
    s.motion_range = r;
  }
}

void study_and_files_from_json(const json& j, CompressSummary& s) {
  if (j.contains("stress_control")) {
    const json& o = j.at("stress_control");
    SummaryStressControl c;
    c.servo_max_speed_m_s = get_num(o, "servo_max_speed_m_s");
    c.servo_relaxation = get_num(o, "servo_relaxation");
    c.settle_band_percent = get_num(o, "settle_band_percent");
    c.rest_fraction = get_num(o, "rest_fraction");
    for (const json& h : o.at("holds"))
      c.holds.push_back({h.at("step").get<int>(), get_num(h, "target_MPa"), get_num(h, "hold_s"),
                         get_num(h, "mean_stress_MPa"), get_num(h, "error_percent"),
                         get_num(h, "overshoot_percent"), get_num(h, "settling_time_s"),
                         get_num(h, "strain_settled"), get_num(h, "strain_end"),
                         get_num(h, "creep_strain"), h.at("rows").get<int>(),
                         h.at("complete").get<bool>()});
    s.stress_control = c;
  }
  if (j.contains("comparison") && j.at("comparison").contains("study")) {
    const json& o = j.at("comparison").at("study");
    SummaryStudy c;
    c.source = o.at("source").get<std::string>();
    c.denominator = o.at("denominator").get<std::string>();
    for (const json& p : o.at("points"))
      c.points.push_back({get_num(p, "stress_MPa"), get_num(p, "strain_study"),
                          get_num(p, "strain"), get_num(p, "E_R")});
    c.mean_E_R = get_num(o, "mean_E_R");
    c.max_E_R = get_num(o, "max_E_R");
    c.study_own_mean_E_R = get_num(o.at("study_own_E_R"), "mean");
    c.study_own_max_E_R = get_num(o.at("study_own_E_R"), "max");
    for (const json& v : o.at("contacts"))
      c.contacts.push_back({get_num(v, "stress_MPa"), get_num(v, "study"), get_num(v, "ours")});
    for (const json& v : o.at("max_contact_force_N"))
      c.max_contact_force_N.push_back(
          {get_num(v, "stress_MPa"), get_num(v, "study"), get_num(v, "ours")});
    for (const json& v : o.value("particle_force_N", json::array()))
      c.particle_force_N.push_back({get_num(v, "stress_MPa"), get_num(v, "study"),
                                    get_num(v, "magnitude_sum_max"), get_num(v, "vector_sum_max")});
    const json& mr = o.at("motion_range_mm");
    c.motion_upper_study_mm = get_num(mr.at("upper"), "study");
    c.motion_upper_mm = get_num(mr.at("upper"), "ours");
    c.motion_lower_study_mm = get_num(mr.at("lower"), "study");
    c.motion_lower_mm = get_num(mr.at("lower"), "ours");
    c.porosity_bed = get_num(o.at("porosity"), "bed");
    c.porosity_final = get_num(o.at("porosity"), "final");
    s.study = c;
  }
  if (j.contains("files")) {
    const json& f = j.at("files");
    if (f.contains("plots")) s.plot_files = f.at("plots").get<std::vector<std::string>>();
    if (f.contains("vtk")) s.vtk_files = f.at("vtk").get<std::vector<std::string>>();
  }
}

}  // namespace

json to_json(const CompressSummary& s) {
  json j;
  head_to_json(s, j);
  tables_to_json(s, j);
  study_and_files_to_json(s, j);
  return j;
}

CompressSummary compress_summary_from_json(const json& j) {
  CompressSummary s;
  head_from_json(j, s);
  tables_from_json(j, s);
  study_and_files_from_json(j, s);
  return s;
}

CompressSummary read_compress_summary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": missing (the run failed?)");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
  try {
    return compress_summary_from_json(j);
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": unexpected content: " + e.what());
  }
}

std::string summary_text(const CompressSummary& s, const std::filesystem::path& out) {
  std::ostringstream t;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "sample: %zu particles (%ld spheres), %.3f kg; bed %.1f mm, porosity %.3f, dry "
                "density %.0f kg/m^3\n",
                static_cast<std::size_t>(s.sample.particles), s.sample.spheres, s.sample.mass_kg,
                s.bed.height_mm, s.bed.porosity, s.bed.dry_density_kg_m3);
  t << buf;
  if (const SummaryLevelling& v = s.bed.levelling; v.stress_kPa > 0) {
    std::snprintf(buf, sizeof buf,
                  "levelled at %.3g kPa: highest top %.1f -> %.1f mm above the mean surface "
                  "(bed %.1f -> %.1f mm)\n",
                  v.stress_kPa, v.top_max_before_mm - v.height_before_mm,
                  s.bed.top_max_mm - s.bed.height_mm, v.height_before_mm, s.bed.height_mm);
    t << buf;
  }
  std::snprintf(buf, sizeof buf,
                "loading: %s; inertial number max %.2g, kinetic/elastic max %.2g\n",
                s.loading.stop_reason.c_str(), s.loading.quasi_static.inertial_number_max,
                s.loading.quasi_static.kinetic_elastic_ratio_max);
  t << buf;
  for (const SummaryStressDrop& d : s.loading.stress_drops) {
    std::snprintf(buf, sizeof buf,
                  "  stress drop at strain %.4f-%.4f: %.3f -> %.3f MPa, floor %.3f -> %.3f MPa, "
                  "elastic %.3g -> %.3g J, kinetic up to %.3g J (%s)\n",
                  d.strain[0], d.strain[1], d.stress_MPa[0], d.stress_MPa[1], d.floor_stress_MPa[0],
                  d.floor_stress_MPa[1], d.elastic_J[0], d.elastic_J[1], d.kinetic_J_max,
                  d.reading.c_str());
    t << buf;
  }
  for (const SummaryModulus& m : s.moduli) {
    std::snprintf(buf, sizeof buf, "  E_s over %.2f-%.2f MPa: %.1f MPa\n", m.stress_MPa[0],
                  m.stress_MPa[1], m.modulus_MPa);
    t << buf;
  }
  t << "  state      strain   stress[MPa]  chains  strong  max force[N]  coord\n";
  for (const SummaryState& m : s.states) {
    std::snprintf(buf, sizeof buf, "  %-10s %.4f   %9.3f  %6ld  %6ld  %12.1f  %.2f\n",
                  m.state.c_str(), m.strain, m.stress_MPa, m.force_chains, m.strong_chains,
                  m.max_contact_force_N, m.coordination_number);
    t << buf;
  }
  if (s.stress_control)
    for (const SummaryHold& h : s.stress_control->holds) {
      std::snprintf(buf, sizeof buf,
                    "  hold %d at %.3f MPa: mean %.4f MPa (%+.2f %%), overshoot %.1f %%, settled "
                    "after %.4g s, creep strain %.5f%s\n",
                    h.step, h.target_MPa, h.mean_stress_MPa, h.error_percent, h.overshoot_percent,
                    h.settling_time_s, h.creep_strain, h.complete ? "" : " (incomplete)");
      t << buf;
    }
  t << "  force on particles [N]: state, largest / mean |sum F| (vector sum), largest / mean "
       "sum |F| (magnitudes)\n";
  for (const SummaryState& m : s.states) {
    std::snprintf(buf, sizeof buf, "  %-10s %9.1f %9.1f   %9.1f %9.1f\n", m.state.c_str(),
                  m.particle_vector_sum_max_N, m.particle_vector_sum_mean_N,
                  m.particle_magnitude_sum_max_N, m.particle_magnitude_sum_mean_N);
    t << buf;
  }
  if (s.motion_range) {
    const SummaryMotionRange& r = *s.motion_range;
    std::snprintf(buf, sizeof buf,
                  "  motion range of %ld tracked particles (lower | middle | upper third): max "
                  "%.2f | %.2f | %.2f mm, mean %.2f | %.2f | %.2f mm\n",
                  r.particles, r.max_displacement_mm[0], r.max_displacement_mm[1],
                  r.max_displacement_mm[2], r.mean_displacement_mm[0], r.mean_displacement_mm[1],
                  r.mean_displacement_mm[2]);
    t << buf;
  }
  if (s.study) {
    const SummaryStudy& c = *s.study;
    t << "  beside the source study (E_R = |strain - strain_study| / strain_study):\n";
    for (const SummaryStudyPoint& p : c.points) {
      std::snprintf(buf, sizeof buf, "    %5.2f MPa: strain %.4f, study %.3f, E_R %.3f\n",
                    p.stress_MPa, p.strain, p.strain_study, p.E_R);
      t << buf;
    }
    std::snprintf(buf, sizeof buf, "    mean E_R %.3f (the study's own simulation vs lab: %.2f)\n",
                  c.mean_E_R, c.study_own_mean_E_R);
    t << buf;
    for (std::size_t k = 0; k < c.contacts.size(); ++k) {
      std::snprintf(buf, sizeof buf, "    %5.2f MPa: contacts %.0f (study %.0f)",
                    c.contacts[k].stress_MPa, c.contacts[k].ours, c.contacts[k].study);
      t << buf;
      if (k < c.max_contact_force_N.size()) {
        std::snprintf(buf, sizeof buf, ", max contact force %.0f N (study %.0f N)",
                      c.max_contact_force_N[k].ours, c.max_contact_force_N[k].study);
        t << buf;
      }
      t << "\n";
    }
  }
  for (const std::string& w : s.dem.warnings) t << "  warning: " << w << "\n";
  t << "results in " << out.string() << "\n";
  return t.str();
}

}  // namespace pipelines

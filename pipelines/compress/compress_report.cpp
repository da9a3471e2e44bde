#include "pipelines/compress/compress_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pipelines/common/csv.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/compress/plots.hpp"
#include "pipelines/compress/vtk_output.hpp"

namespace pipelines {
namespace {

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// The analysis states: the typical points (nearest stored state), the user stresses, the
/// first and the final state; by strain, without duplicates.
std::vector<std::pair<std::string, std::size_t>> analysis_states(const CompressionRun& run,
                                                                 const MacroAnalysis& macro) {
  std::vector<std::pair<std::string, std::size_t>> st;
  st.push_back({"initial", 0});
  for (const TypicalPoint& t : macro.typical)
    st.push_back({t.name, nearest_snapshot(run.snapshots, t.strain)});
  for (std::size_t k = 0; k < run.snapshots.size(); ++k)
    if (run.snapshots[k].label.rfind("stress ", 0) == 0) st.push_back({run.snapshots[k].label, k});
  st.push_back({"final", run.snapshots.size() - 1});
  std::stable_sort(st.begin(), st.end(), [&](const auto& a, const auto& b) {
    return run.snapshots[a.second].strain < run.snapshots[b.second].strain;
  });
  return st;
}

}  // namespace

CompressReport write_compress_results(const CompressSpec& spec, const CompressionRun& run,
                                      const std::string& config_name,
                                      const std::filesystem::path& out) {
  CompressReport rep;
  rep.macro = analyse_macro(run.curve, spec.analysis.moduli_breaks, spec.analysis.typical_points);
  if (!spec.analysis.experimental.empty())
    rep.macro.experiment =
        compare_with_experiment(run.curve, read_experimental_csv(spec.analysis.experimental));

  // --- stress_strain.csv ------------------------------------------------------------------
  {
    AtomicFile f(out / "stress_strain.csv");
    std::ostream& o = f.stream();
    o << "step,time_s,platen_z_m,strain,stress_MPa,stress_bottom_MPa,tangent_modulus_MPa,porosity,"
         "kinetic_J,elastic_J,kinetic_elastic_ratio,inertial_number,contacts\n";
    for (std::size_t k = 0; k < run.curve.size(); ++k) {
      const CurvePoint& p = run.curve[k];
      csv_row(o, p.step, p.time, p.platen_z, p.strain, p.stress * 1e-6, p.stress_bottom * 1e-6,
              rep.macro.tangent[k] * 1e-6, p.porosity, p.kinetic, p.elastic,
              p.elastic > 0 ? p.kinetic / p.elastic : 0.0, p.inertial_number, p.contacts);
    }
    f.commit();
  }

  // --- micro analysis at the analysis states ----------------------------------------------
  const auto states = analysis_states(run, rep.macro);
  for (const auto& [name, idx] : states) {
    MicroState m = analyse_state(run.snapshots[idx], run, spec.analysis.strong_fraction,
                                 spec.analysis.height_bins);
    m.label = name;
    rep.micro.push_back(m);
  }
  // Motion between consecutive distinct stored states (a typical point and a requested
  // stress may fall on the same state: no zero-length interval).
  std::vector<MotionStats> motion;
  std::size_t prev = 0;
  for (std::size_t k = 1; k < states.size(); ++k) {
    if (states[k].second == states[prev].second) continue;
    MotionStats ms =
        analyse_motion(run.snapshots[states[prev].second], run.snapshots[states[k].second]);
    ms.from = states[prev].first;
    ms.to = states[k].first;
    motion.push_back(ms);
    prev = k;
  }

  // --- summary.json -----------------------------------------------------------------------
  nlohmann::json j;
  j["config"] = config_name;
  const ParticleSet& ps = run.particles;
  j["sample"] = {{"particles", ps.particles.size()},
                 {"spheres", ps.n_spheres},
                 {"mass_kg", ps.mass},
                 {"solid_volume_m3", ps.volume},
                 {"mean_size_mm", run.mean_size * 1e3},
                 {"largest_length_mm", ps.largest_length * 1e3}};
  for (int k = 0; k < core::kNumShapeClasses; ++k)
    j["sample"]["shape_count"][std::string(core::shape_name(core::ShapeClass(k)))] = ps.shape_count[k];
  // Per (sieve class, shape class): target ratio, what was drawn, from which templates, and
  // any fallback taken (particle_factory.hpp).
  j["sample"]["cells"] = nlohmann::json::array();
  for (const CellStats& c : ps.cells) {
    nlohmann::json t = nlohmann::json::array();
    for (const auto& [name, n] : c.templates) t.push_back({{"name", name}, {"count", n}});
    j["sample"]["cells"].push_back({{"sieve_mm", {c.lower * 1e3, c.upper * 1e3}},
                                    {"shape", core::to_string(c.shape)},
                                    {"target_ratio", c.target_ratio},
                                    {"count", c.count},
                                    {"mass_kg", c.mass},
                                    {"templates", t},
                                    {"source", c.source},
                                    {"fallback", c.fallback}});
  }
  for (const ClassStats& c : ps.classes)
    j["sample"]["classes"].push_back({{"resolved_mm", {c.lower * 1e3, c.upper * 1e3}},
                                      {"table_percent", c.table_percent},
                                      {"target_kg", c.target_mass},
                                      {"mass_kg", c.mass},
                                      {"percent", 100.0 * c.mass / ps.mass},
                                      {"count", c.count}});
  j["bed"] = {{"height_mm", run.bed.height * 1e3},
              {"height_rule", "mean over 10x10 columns (inside 0.8 R) of the highest sphere top"},
              {"top_max_mm", run.bed.top_max * 1e3},
              {"porosity", run.bed.porosity},
              {"dry_density_kg_m3", run.bed.dry_density},
              {"deposition_time_s", run.bed.time},
              {"deposition_steps", run.bed.steps},
              {"deposition_wall_s", run.bed.wall_seconds},
              {"final_rms_speed_m_s", run.bed.rms_speed}};
  j["dem"] = {{"dt_s", run.dt},
              {"rayleigh_time_min_s", run.rayleigh_time},
              {"dt_over_rayleigh", run.dt / run.rayleigh_time},
              {"spheres", run.n_spheres},
              {"warnings", run.warnings}};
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
  j["loading"] = {{"rate_m_s", spec.loading.rate},
                  {"initial_height_mm", run.initial_height * 1e3},
                  {"target_stress_MPa", spec.loading.target_stress * 1e-6},
                  {"target_reached", run.target_reached},
                  {"stop_reason", run.stop_reason},
                  {"final_stress_MPa", s_final * 1e-6},
                  {"final_strain", run.curve.back().strain},
                  {"final_porosity", run.curve.back().porosity},
                  {"steps", run.loading_steps},
                  {"wall_s", run.loading_wall_seconds},
                  {"quasi_static",
                   {{"rule", "rows with stress > 5 % of the final stress"},
                    {"inertial_number_max", i_max},
                    {"inertial_number_mean", n_q ? i_mean / n_q : 0.0},
                    {"kinetic_elastic_ratio_max", ratio_max}}}};
  for (const ModulusInterval& m : rep.macro.moduli)
    j["moduli"].push_back({{"stress_MPa", {m.stress_lo * 1e-6, m.stress_hi * 1e-6}},
                           {"strain", {num(m.strain_lo), num(m.strain_hi)}},
                           {"modulus_MPa", num(m.modulus * 1e-6)}});
  for (double s : {1e6, 2e6, 4e6}) {
    char key[32];
    std::snprintf(key, sizeof key, "%g_MPa", s * 1e-6);
    j["strain_at"][key] = num(strain_at_stress(run.curve, s));
  }
  for (const TypicalPoint& t : rep.macro.typical)
    j["typical_points"].push_back(
        {{"name", t.name}, {"strain", t.strain}, {"stress_MPa", t.stress * 1e-6}});
  if (rep.macro.experiment) {
    const ExperimentComparison& e = *rep.macro.experiment;
    j["experiment"]["file"] = spec.analysis.experimental.string();
    j["experiment"]["relative_error_max"] = num(e.max_error);
    j["experiment"]["relative_error_mean"] = num(e.mean_error);
    for (std::size_t k = 0; k < e.stress.size(); ++k)
      j["experiment"]["points"].push_back({{"stress_MPa", e.stress[k] * 1e-6},
                                           {"strain_measured", e.strain_measured[k]},
                                           {"strain_simulated", e.strain_simulated[k]},
                                           {"relative_error", e.relative_error[k]}});
  }
  for (const MicroState& m : rep.micro) {
    nlohmann::json s = {{"state", m.label},
                        {"strain", m.strain},
                        {"stress_MPa", m.stress * 1e-6},
                        {"height_mm", m.height * 1e3},
                        {"force_chains", m.chains},
                        {"strong_chains", m.strong},
                        {"weak_chains", m.weak},
                        {"strong_fraction", m.chains ? double(m.strong) / m.chains : 0.0},
                        {"max_contact_force_N", m.max_force},
                        {"max_wall_contact_force_N", m.max_wall_force},
                        {"mean_contact_force_N", m.mean_force},
                        {"coordination_number", m.coordination},
                        {"chains_by_third",
                         {{"lower", m.chains_by_third[0]},
                          {"middle", m.chains_by_third[1]},
                          {"upper", m.chains_by_third[2]}}},
                        {"strong_by_third",
                         {{"lower", m.strong_by_third[0]},
                          {"middle", m.strong_by_third[1]},
                          {"upper", m.strong_by_third[2]}}},
                        {"max_force_by_third_N",
                         {{"lower", m.max_force_by_third[0]},
                          {"middle", m.max_force_by_third[1]},
                          {"upper", m.max_force_by_third[2]}}},
                        {"resultant_force",
                         {{"mean_N", m.resultant_mean},
                          {"mean_abs_cos_to_vertical", m.resultant_mean_abs_cos},
                          {"mostly_vertical_fraction", m.resultant_vertical_fraction},
                          {"radially_outward_fraction", m.resultant_outward_fraction}}},
                        {"porosity_by_height", m.porosity_by_height}};
    j["states"].push_back(s);
    if (m.label.size() == 1)
      j["table4"].push_back({{"point", m.label},
                             {"stress_MPa", m.stress * 1e-6},
                             {"force_chains", m.chains},
                             {"max_contact_force_N", m.max_force}});
  }
  for (const MotionStats& m : motion) {
    auto third = [](const double* v) {
      return nlohmann::json{{"lower", v[0]}, {"middle", v[1]}, {"upper", v[2]}};
    };
    j["motion"].push_back(
        {{"from", m.from},
         {"to", m.to},
         {"max_displacement_mm",
          third(std::array<double, 3>{m.max_displacement[0] * 1e3, m.max_displacement[1] * 1e3,
                                      m.max_displacement[2] * 1e3}
                    .data())},
         {"mean_displacement_mm",
          third(std::array<double, 3>{m.mean_displacement[0] * 1e3, m.mean_displacement[1] * 1e3,
                                      m.mean_displacement[2] * 1e3}
                    .data())},
         {"mean_vertical_displacement_mm",
          third(std::array<double, 3>{m.mean_vertical_displacement[0] * 1e3,
                                      m.mean_vertical_displacement[1] * 1e3,
                                      m.mean_vertical_displacement[2] * 1e3}
                    .data())},
         {"max_rotation_deg", third(std::array<double, 3>{m.max_rotation[0] * 180 / M_PI,
                                                          m.max_rotation[1] * 180 / M_PI,
                                                          m.max_rotation[2] * 180 / M_PI}
                                        .data())},
         {"mean_angular_speed_rad_s", third(m.mean_angular_speed)}});
  }

  // --- plots and VTK ----------------------------------------------------------------------
  std::vector<std::size_t> state_idx;
  std::vector<std::string> state_names;
  for (const auto& [name, idx] : states) {
    state_idx.push_back(idx);
    state_names.push_back(name);
  }
  if (spec.output.plots) {
    const double slab =
        spec.analysis.section_thickness > 0 ? spec.analysis.section_thickness : 2.0 * run.mean_size;
    j["files"]["plots"] = write_compression_plots(run, rep.macro, state_idx, state_names,
                                                  spec.analysis.strong_fraction, slab, out);
  }
  if (spec.output.vtk)
    j["files"]["vtk"] = write_vtk_series(run, state_idx, state_names, spec.analysis.strong_fraction,
                                         spec.output.vtk_contacts, out);
  write_file_atomic(out / "summary.json", j.dump(2) + "\n");

  // --- terminal report ------------------------------------------------------------------
  std::ostringstream t;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "sample: %zu particles (%ld spheres), %.3f kg; bed %.1f mm, porosity %.3f, dry "
                "density %.0f kg/m^3\n",
                ps.particles.size(), ps.n_spheres, ps.mass, run.bed.height * 1e3, run.bed.porosity,
                run.bed.dry_density);
  t << buf;
  std::snprintf(buf, sizeof buf,
                "loading: %s; inertial number max %.2g, kinetic/elastic max %.2g\n",
                run.stop_reason.c_str(), i_max, ratio_max);
  t << buf;
  for (const ModulusInterval& m : rep.macro.moduli) {
    std::snprintf(buf, sizeof buf, "  E_s over %.2f-%.2f MPa: %.1f MPa\n", m.stress_lo * 1e-6,
                  m.stress_hi * 1e-6, m.modulus * 1e-6);
    t << buf;
  }
  t << "  state      strain   stress[MPa]  chains  strong  max force[N]  coord\n";
  for (const MicroState& m : rep.micro) {
    std::snprintf(buf, sizeof buf, "  %-10s %.4f   %9.3f  %6ld  %6ld  %12.1f  %.2f\n",
                  m.label.c_str(), m.strain, m.stress * 1e-6, m.chains, m.strong, m.max_force,
                  m.coordination);
    t << buf;
  }
  t << "results in " << out.string() << "\n";
  rep.text = t.str();
  return rep;
}

}  // namespace pipelines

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

/// Motion between consecutive distinct analysis states (a typical point and a requested
/// stress may fall on the same state: no zero-length interval).
std::vector<MotionStats> motion_between(
    const CompressionRun& run, const std::vector<std::pair<std::string, std::size_t>>& states) {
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
  return motion;
}

}  // namespace

void write_stress_strain_csv(const std::filesystem::path& file, const CompressionRun& run,
                             const MacroAnalysis& macro) {
  AtomicFile f(file);
  std::ostream& o = f.stream();
  o << "step,time_s,platen_z_m,strain,stress_MPa,stress_bottom_MPa,tangent_modulus_MPa,porosity,"
       "kinetic_J,elastic_J,kinetic_elastic_ratio,inertial_number,contacts,bed_height_m"
    << (run.stress_controlled ? ",target_stress_MPa\n" : "\n");
  for (std::size_t k = 0; k < run.curve.size(); ++k) {
    const CurvePoint& p = run.curve[k];
    if (run.stress_controlled)
      csv_row(o, p.step, p.time, p.platen_z, p.strain, p.stress * 1e-6, p.stress_bottom * 1e-6,
              macro.tangent[k] * 1e-6, p.porosity, p.kinetic, p.elastic,
              p.elastic > 0 ? p.kinetic / p.elastic : 0.0, p.inertial_number, p.contacts, p.height,
              p.target_stress * 1e-6);
    else
      csv_row(o, p.step, p.time, p.platen_z, p.strain, p.stress * 1e-6, p.stress_bottom * 1e-6,
              macro.tangent[k] * 1e-6, p.porosity, p.kinetic, p.elastic,
              p.elastic > 0 ? p.kinetic / p.elastic : 0.0, p.inertial_number, p.contacts, p.height);
  }
  f.commit();
}

void write_trajectories_csv(const std::filesystem::path& file, const CompressionRun& run) {
  AtomicFile f(file);
  std::ostream& o = f.stream();
  o << "particle_id,step,time_s,strain,x_m,y_m,z_m,omega_x_rad_s,omega_y_rad_s,omega_z_rad_s,"
       "max_speed_m_s\n";
  for (const TrajectorySample& t : run.trajectory)
    csv_row(o, t.body, t.step, t.time, t.strain, t.position.x, t.position.y, t.position.z,
            t.angular_velocity.x, t.angular_velocity.y, t.angular_velocity.z, t.max_speed);
  f.commit();
}

CompressReport write_compress_results(const CompressSpec& spec, const CompressionRun& run,
                                      const std::string& config_name,
                                      const std::filesystem::path& out) {
  CompressReport rep;
  rep.macro = analyse_macro(run.curve, spec.analysis.moduli_breaks, spec.analysis.typical_points);
  if (!spec.analysis.experimental.empty())
    rep.macro.experiment =
        compare_with_experiment(run.curve, read_experimental_csv(spec.analysis.experimental));
  write_stress_strain_csv(out / "stress_strain.csv", run, rep.macro);
  if (!run.trajectory.empty()) write_trajectories_csv(out / "trajectories.csv", run);

  // Micro analysis at the analysis states.
  const auto states = analysis_states(run, rep.macro);
  for (const auto& [name, idx] : states) {
    MicroState m = analyse_state(run.snapshots[idx], run, spec.analysis.strong_fraction,
                                 spec.analysis.height_bins);
    m.label = name;
    rep.micro.push_back(m);
  }
  rep.summary = make_compress_summary(spec, run, rep.macro, rep.micro, motion_between(run, states),
                                      config_name);

  // Plots and VTK, then summary.json (which lists their files).
  std::vector<std::size_t> state_idx;
  std::vector<std::string> state_names;
  for (const auto& [name, idx] : states) {
    state_idx.push_back(idx);
    state_names.push_back(name);
  }
  if (spec.output.plots) {
    const double slab = section_slab(spec.analysis, run.mean_size);
    CurveNotes notes;
    char cap[160];
    std::snprintf(cap, sizeof cap, "%s: %zu particles; %s %.0f mm in the %.0f mm drum",
                  std::filesystem::path(config_name).filename().string().c_str(),
                  run.particles.particles.size(),
                  run.platen_radius < run.drum_radius ? "indenter" : "full platen",
                  2e3 * run.platen_radius, 2e3 * run.drum_radius);
    notes.caption = cap;
    if (rep.summary.study) {
      for (const SummaryStudyPoint& p : rep.summary.study->points)
        notes.reference.push_back({p.strain_study, p.stress_MPa * 1e6});
      notes.reference_name = "source study";
    }
    rep.summary.plot_files = write_compression_plots(
        run, rep.macro, state_idx, state_names, spec.analysis.strong_fraction, slab, out, notes);
  }
  if (spec.output.vtk)
    rep.summary.vtk_files = write_vtk_series(
        run, state_idx, state_names, spec.analysis.strong_fraction, spec.output.vtk_contacts, out);
  // Not listed in summary.json, whose content stays that of the analysis states.
  if (spec.output.vtk) write_vtk_animation(run, out);
  write_file_atomic(out / "summary.json", to_json(rep.summary).dump(2) + "\n");
  rep.text = summary_text(rep.summary, out);
  return rep;
}

}  // namespace pipelines

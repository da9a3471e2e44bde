#include "pipelines/compress/compress_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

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
  s.sample.mass_kg = ps.mass;
  s.sample.solid_volume_m3 = ps.volume;
  s.sample.mean_size_mm = run.mean_size * 1e3;
  s.sample.largest_length_mm = ps.largest_length * 1e3;
  for (int k = 0; k < kShapeClasses; ++k) s.sample.shape_count[k] = ps.shape_count[k];
  for (const ClassStats& c : ps.classes)
    s.sample.classes.push_back({{c.lower * 1e3, c.upper * 1e3},
                                c.table_percent,
                                c.target_mass,
                                c.mass,
                                100.0 * c.mass / ps.mass,
                                c.count});

  s.bed = {
      run.bed.height * 1e3,  "mean over 10x10 columns (inside 0.8 R) of the highest sphere top",
      run.bed.top_max * 1e3, run.bed.porosity,
      run.bed.dry_density,   run.bed.time,
      run.bed.steps,         run.bed.wall_seconds,
      run.bed.rms_speed};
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
  l.target_stress_MPa = spec.loading.target_stress * 1e-6;
  l.target_reached = run.target_reached;
  l.stop_reason = run.stop_reason;
  l.final_stress_MPa = s_final * 1e-6;
  l.final_strain = run.curve.back().strain;
  l.final_porosity = run.curve.back().porosity;
  l.steps = run.loading_steps;
  l.wall_s = run.loading_wall_seconds;
  l.quasi_static = {"rows with stress > 5 % of the final stress", i_max, n_q ? i_mean / n_q : 0.0,
                    ratio_max};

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
  for (const MicroState& m : micro) {
    SummaryState st;
    st.state = m.label;
    st.strain = m.strain;
    st.stress_MPa = m.stress * 1e-6;
    st.height_mm = m.height * 1e3;
    st.force_chains = m.chains;
    st.strong_chains = m.strong;
    st.weak_chains = m.weak;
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
    s.states.push_back(st);
    if (m.label.size() == 1) s.table4.push_back({m.label, m.stress * 1e-6, m.chains, m.max_force});
  }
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
  return s;
}

json to_json(const CompressSummary& s) {
  json j;
  j["config"] = s.config;
  const SummarySample& sa = s.sample;
  j["sample"] = {{"particles", sa.particles},       {"spheres", sa.spheres},
                 {"mass_kg", sa.mass_kg},           {"solid_volume_m3", sa.solid_volume_m3},
                 {"mean_size_mm", sa.mean_size_mm}, {"largest_length_mm", sa.largest_length_mm}};
  for (int k = 0; k < kShapeClasses; ++k)
    j["sample"]["shape_count"][std::string(shape_name(ShapeClass(k)))] = sa.shape_count[k];
  for (const SummaryClass& c : sa.classes)
    j["sample"]["classes"].push_back({{"resolved_mm", c.resolved_mm},
                                      {"table_percent", c.table_percent},
                                      {"target_kg", c.target_kg},
                                      {"mass_kg", c.mass_kg},
                                      {"percent", c.percent},
                                      {"count", c.count}});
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
                  {"steps", l.steps},
                  {"wall_s", l.wall_s},
                  {"quasi_static",
                   {{"rule", l.quasi_static.rule},
                    {"inertial_number_max", l.quasi_static.inertial_number_max},
                    {"inertial_number_mean", l.quasi_static.inertial_number_mean},
                    {"kinetic_elastic_ratio_max", l.quasi_static.kinetic_elastic_ratio_max}}}};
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
                           {"porosity_by_height", m.porosity_by_height}});
  for (const SummaryTable4Row& r : s.table4)
    j["table4"].push_back({{"point", r.point},
                           {"stress_MPa", r.stress_MPa},
                           {"force_chains", r.force_chains},
                           {"max_contact_force_N", r.max_contact_force_N}});
  for (const SummaryMotion& m : s.motion)
    j["motion"].push_back(
        {{"from", m.from},
         {"to", m.to},
         {"max_displacement_mm", thirds(m.max_displacement_mm)},
         {"mean_displacement_mm", thirds(m.mean_displacement_mm)},
         {"mean_vertical_displacement_mm", thirds(m.mean_vertical_displacement_mm)},
         {"max_rotation_deg", thirds(m.max_rotation_deg)},
         {"mean_angular_speed_rad_s", thirds(m.mean_angular_speed_rad_s)}});
  if (s.plot_files) j["files"]["plots"] = *s.plot_files;
  if (s.vtk_files) j["files"]["vtk"] = *s.vtk_files;
  return j;
}

CompressSummary compress_summary_from_json(const json& j) {
  CompressSummary s;
  s.config = j.at("config").get<std::string>();
  const json& sa = j.at("sample");
  s.sample.particles = sa.at("particles").get<std::uint64_t>();
  s.sample.spheres = sa.at("spheres").get<long>();
  s.sample.mass_kg = get_num(sa, "mass_kg");
  s.sample.solid_volume_m3 = get_num(sa, "solid_volume_m3");
  s.sample.mean_size_mm = get_num(sa, "mean_size_mm");
  s.sample.largest_length_mm = get_num(sa, "largest_length_mm");
  for (int k = 0; k < kShapeClasses; ++k)
    s.sample.shape_count[k] =
        sa.at("shape_count").at(std::string(shape_name(ShapeClass(k)))).get<int>();
  for (const json& c : sa.value("classes", json::array()))
    s.sample.classes.push_back({c.at("resolved_mm").get<std::array<double, 2>>(),
                                get_num(c, "table_percent"), get_num(c, "target_kg"),
                                get_num(c, "mass_kg"), get_num(c, "percent"),
                                c.at("count").get<int>()});
  const json& b = j.at("bed");
  s.bed = {get_num(b, "height_mm"),
           b.at("height_rule").get<std::string>(),
           get_num(b, "top_max_mm"),
           get_num(b, "porosity"),
           get_num(b, "dry_density_kg_m3"),
           get_num(b, "deposition_time_s"),
           b.at("deposition_steps").get<long>(),
           get_num(b, "deposition_wall_s"),
           get_num(b, "final_rms_speed_m_s")};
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
  sl.steps = l.at("steps").get<long>();
  sl.wall_s = get_num(l, "wall_s");
  const json& q = l.at("quasi_static");
  sl.quasi_static = {q.at("rule").get<std::string>(), get_num(q, "inertial_number_max"),
                     get_num(q, "inertial_number_mean"), get_num(q, "kinetic_elastic_ratio_max")};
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
    s.states.push_back(st);
  }
  for (const json& r : j.value("table4", json::array()))
    s.table4.push_back({r.at("point").get<std::string>(), get_num(r, "stress_MPa"),
                        r.at("force_chains").get<long>(), get_num(r, "max_contact_force_N")});
  for (const json& m : j.value("motion", json::array()))
    s.motion.push_back({m.at("from").get<std::string>(), m.at("to").get<std::string>(),
                        get_thirds<double>(m.at("max_displacement_mm")),
                        get_thirds<double>(m.at("mean_displacement_mm")),
                        get_thirds<double>(m.at("mean_vertical_displacement_mm")),
                        get_thirds<double>(m.at("max_rotation_deg")),
                        get_thirds<double>(m.at("mean_angular_speed_rad_s"))});
  if (j.contains("files")) {
    const json& f = j.at("files");
    if (f.contains("plots")) s.plot_files = f.at("plots").get<std::vector<std::string>>();
    if (f.contains("vtk")) s.vtk_files = f.at("vtk").get<std::vector<std::string>>();
  }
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
  std::snprintf(buf, sizeof buf,
                "loading: %s; inertial number max %.2g, kinetic/elastic max %.2g\n",
                s.loading.stop_reason.c_str(), s.loading.quasi_static.inertial_number_max,
                s.loading.quasi_static.kinetic_elastic_ratio_max);
  t << buf;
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
  t << "results in " << out.string() << "\n";
  return t.str();
}

}  // namespace pipelines

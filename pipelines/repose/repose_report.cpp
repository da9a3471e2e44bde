#include "pipelines/repose/repose_report.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "pipelines/common/csv.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/compress/plots.hpp"
#include "pipelines/compress/run_records.hpp"
#include "pipelines/compress/vtk_output.hpp"

namespace pipelines {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// Distinct colours for the sectors (Okabe-Ito, then darker repeats).
std::array<int, 3> sector_colour(int k) {
  static const std::array<std::array<int, 3>, 8> c{{{0, 114, 178},
                                                    {213, 94, 0},
                                                    {0, 158, 115},
                                                    {204, 121, 167},
                                                    {230, 159, 0},
                                                    {86, 180, 233},
                                                    {120, 120, 120},
                                                    {0, 0, 0}}};
  return c[k % 8];
}

void write_profile_csv(const std::filesystem::path& file, const ReposeRun& run) {
  AtomicFile f(file);
  std::ostream& o = f.stream();
  o << "sector,azimuth_lo_deg,azimuth_hi_deg,r_m,z_top_m,height_above_base_m,on_flank\n";
  const HeapAngle& h = run.heap;
  for (std::size_t k = 0; k < h.profiles.size(); ++k) {
    const SectorProfile& p = h.profiles[k];
    for (const ProfilePoint& q : p.points)
      csv_row(o, k, p.azimuth_lo * kRadToDeg, p.azimuth_hi * kRadToDeg, q.r, q.z, q.z - h.z_base,
              (q.z >= h.z_low && q.z <= h.z_high) ? 1 : 0);
  }
  f.commit();
}

void write_heap_plot(const std::filesystem::path& file, const ReposeRun& run,
                     const std::string& caption) {
  const HeapAngle& h = run.heap;
  std::vector<PlotSeries> series;
  for (std::size_t k = 0; k < h.profiles.size(); ++k) {
    const SectorProfile& p = h.profiles[k];
    PlotSeries s;
    char name[96];
    std::snprintf(name, sizeof name, "%.0f-%.0f deg", p.azimuth_lo * kRadToDeg,
                  p.azimuth_hi * kRadToDeg);
    s.name = name;
    s.rgb = sector_colour(static_cast<int>(k));
    s.markers = true;
    for (const ProfilePoint& q : p.points) {
      s.x.push_back(q.r * 1e3);
      s.y.push_back((q.z - h.z_base) * 1e3);
    }
    series.push_back(s);
    if (!h.fits[k]) continue;
    const FlankFit& f = *h.fits[k];
    PlotSeries line;
    std::snprintf(name, sizeof name, "  fit %.1f deg", f.angle * kRadToDeg);
    line.name = name;
    line.rgb = s.rgb;
    const double r1 = h.foot[k] ? *h.foot[k] : f.r_max;
    for (double r : {f.r_min, r1}) {
      line.x.push_back(r * 1e3);
      line.y.push_back((f.intercept + f.slope * r - h.z_base) * 1e3);
    }
    series.push_back(line);
  }
  char title[160];
  std::snprintf(title, sizeof title, "Heap profile by sector: %.1f +- %.1f deg (%s)",
                h.angle_deg.mean, h.angle_deg.std, caption.c_str());
  write_line_plot(file, title, "radial distance r [mm]", "height above the plate [mm]", series);
}

/// particles.vtp of the final state through compress's writer (a run record holding only
/// what it reads: the spheres' radii and bodies, the particles' shape classes).
void write_final_vtp(const std::filesystem::path& file, const ReposeRun& run) {
  CompressionRun rec;
  rec.particles = run.particles;
  rec.sphere_radius = run.sphere_radius;
  rec.sphere_body = run.sphere_body;
  StateSnapshot s;
  s.label = "final";
  s.time = run.rest_end;
  s.sphere_pos = run.sphere_pos;
  s.body_pos = run.body_pos;
  s.body_vel = run.body_vel;
  s.body_omega = run.body_omega;
  s.body_contact_force = run.body_contact_force;
  AtomicFile f(file);
  write_particles_vtp(f.stream(), rec, s);
  f.commit();
}

nlohmann::json mean_std_json(const MeanStd& m, double scale = 1) {
  return {{"mean", m.mean * scale}, {"std", m.std * scale}, {"n", m.n}};
}

}  // namespace

nlohmann::json repose_summary(const ReposeSpec& spec, const ReposeRun& run,
                              const std::string& config_name) {
  using nlohmann::json;
  const HeapAngle& h = run.heap;
  json sectors = json::array();
  for (std::size_t k = 0; k < h.profiles.size(); ++k) {
    json s = {{"sector", k},
              {"azimuth_deg",
               {h.profiles[k].azimuth_lo * kRadToDeg, h.profiles[k].azimuth_hi * kRadToDeg}},
              {"profile_points", h.profiles[k].points.size()}};
    if (h.fits[k]) {
      const FlankFit& f = *h.fits[k];
      s["angle_deg"] = f.angle * kRadToDeg;
      s["fit_points"] = f.n_points;
      s["r_range_m"] = {f.r_min, f.r_max};
      s["rms_residual_m"] = f.rms_residual;
    } else {
      s["angle_deg"] = nullptr;
    }
    s["foot_radius_m"] = h.foot[k] ? json(*h.foot[k]) : json(nullptr);
    sectors.push_back(s);
  }
  // The two sides of each vertical section: sectors k and k + N/2.
  json sections = json::array();
  const std::size_t half = h.profiles.size() / 2;
  for (std::size_t k = 0; k < half; ++k) {
    auto side = [&](std::size_t i) {
      return h.fits[i] ? json(h.fits[i]->angle * kRadToDeg) : json(nullptr);
    };
    sections.push_back({{"azimuth_deg", h.profiles[k].azimuth_lo * kRadToDeg},
                        {"side_a_deg", side(k)},
                        {"side_b_deg", side(k + half)}});
  }
  json j;
  j["config"] = config_name;
  j["angle_deg"] = {{"mean", h.angle_deg.mean},
                    {"std", h.angle_deg.std},
                    {"sectors_fitted", h.angle_deg.n},
                    {"per_sector", sectors},
                    {"sections", sections}};
  j["heap"] = {{"height_m", h.height},
               {"radius_m", mean_std_json(h.radius)},
               {"outermost_particle_m", h.outermost},
               {"base_z_m", h.z_base},
               {"flank_z_m", {h.z_low, h.z_high}},
               {"bin_width_m", h.bin_width}};
  j["sample"] = {{"particles", run.particles.particles.size()},
                 {"spheres", run.particles.n_spheres},
                 {"mass_kg", run.particles.mass},
                 {"fill_height_m", run.fill_height},
                 {"fill_top_m", run.fill_top}};
  j["setup"] = {{"cylinder_diameter_m", spec.cylinder.diameter},
                {"cylinder_height_m", spec.cylinder.height},
                {"lift_speed_m_s", spec.cylinder.lift_speed},
                {"plate_spheres", run.n_plate_spheres},
                {"plate_sphere_diameter_m", run.plate_sphere_diameter},
                {"plate_diameter_m", run.plate_diameter},
                {"sectors", spec.angle.sectors},
                {"flank", {spec.angle.flank_low, spec.angle.flank_high}}};
  j["times"] = {
      {"dt_s", run.dt},
      {"rayleigh_time_s", run.rayleigh_time},
      {"steps", run.steps},
      {"fill_end_s", run.fill_end},
      {"lift_end_s", run.lift_end},
      {"rest_end_s", run.rest_end},
      {"rest_rms_speed_m_s", run.rms_speed},
      {"wall_seconds",
       {{"fill", run.fill_wall_seconds},
        {"lift", run.lift_wall_seconds},
        {"rest", run.rest_wall_seconds},
        {"total", run.fill_wall_seconds + run.lift_wall_seconds + run.rest_wall_seconds}}}};
  j["warnings"] = run.warnings;
  return j;
}

std::string write_repose_results(const ReposeSpec& spec, const ReposeRun& run,
                                 const std::string& config_name, const std::filesystem::path& out) {
  nlohmann::json j = repose_summary(spec, run, config_name);
  write_profile_csv(out / "profile.csv", run);
  std::vector<std::string> files{"summary.json", "profile.csv"};
  if (spec.output.plots) {
    write_heap_plot(out / "heap_profile.png", run,
                    std::filesystem::path(config_name).filename().string());
    files.push_back("heap_profile.png");
    files.push_back("heap_profile.svg");
  }
  if (spec.output.vtk) {
    write_final_vtp(out / "particles.vtp", run);
    files.push_back("particles.vtp");
  }
  j["files"] = files;
  write_file_atomic(out / "summary.json", j.dump(2) + "\n");
  const HeapAngle& h = run.heap;
  std::ostringstream t;
  char b[256];
  std::snprintf(b, sizeof b,
                "angle of repose: %.1f deg (std %.1f over %d sectors); heap height %.1f mm, "
                "radius %.1f mm; %zu particles\n",
                h.angle_deg.mean, h.angle_deg.std, h.angle_deg.n, h.height * 1e3,
                h.radius.mean * 1e3, run.particles.particles.size());
  t << b;
  for (std::size_t k = 0; k < h.profiles.size(); ++k) {
    if (h.fits[k])
      std::snprintf(b, sizeof b, "  sector %3.0f-%3.0f deg: %5.1f deg (%d points)\n",
                    h.profiles[k].azimuth_lo * kRadToDeg, h.profiles[k].azimuth_hi * kRadToDeg,
                    h.fits[k]->angle * kRadToDeg, h.fits[k]->n_points);
    else
      std::snprintf(b, sizeof b, "  sector %3.0f-%3.0f deg: no fit (too few flank points)\n",
                    h.profiles[k].azimuth_lo * kRadToDeg, h.profiles[k].azimuth_hi * kRadToDeg);
    t << b;
  }
  for (const std::string& w : run.warnings) t << "warning: " << w << "\n";
  t << "results in " << out.string() << "\n";
  return t.str();
}

}  // namespace pipelines

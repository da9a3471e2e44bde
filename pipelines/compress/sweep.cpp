#include "pipelines/compress/sweep.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pipelines/common/output.hpp"
#include "pipelines/compress/compress_summary.hpp"
#include "pipelines/compress/plots.hpp"

namespace pipelines {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
std::string cell(double v, const char* f = "%.6g") {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
}  // namespace

SweepRow read_sweep_row(const std::filesystem::path& dir, double n) {
  const CompressSummary j = read_compress_summary(dir / "summary.json");
  SweepRow r;
  r.n = n;
  r.porosity = j.bed.porosity;
  r.dry_density = j.bed.dry_density_kg_m3;
  r.strain_1 = j.strain_at_MPa(1);
  r.strain_2 = j.strain_at_MPa(2);
  r.strain_4 = j.strain_at_MPa(4);
  for (const SummaryModulus& m : j.moduli) {
    r.moduli.push_back(m.modulus_MPa * 1e6);
    r.intervals.push_back(cell(m.stress_MPa[0], "%g") + "-" + cell(m.stress_MPa[1], "%.3g") +
                          " MPa");
  }
  r.final_stress = j.loading.final_stress_MPa * 1e6;
  r.final_strain = j.loading.final_strain;
  r.target_reached = j.loading.target_reached;
  return r;
}

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  std::ostringstream s;
  s << "n,porosity,dry_density_kg_m3,strain_at_1MPa,strain_at_2MPa,strain_at_4MPa";
  std::size_t nm = 0;
  for (const SweepRow& r : rows) nm = std::max(nm, r.moduli.size());
  for (std::size_t k = 0; k < nm; ++k) s << ",Es_interval" << k + 1 << "_MPa";
  s << ",final_stress_MPa,final_strain,target_reached\n";
  for (const SweepRow& r : rows) {
    s << r.n << ',' << cell(r.porosity) << ',' << cell(r.dry_density) << ',' << cell(r.strain_1)
      << ',' << cell(r.strain_2) << ',' << cell(r.strain_4);
    for (std::size_t k = 0; k < nm; ++k)
      s << ',' << (k < r.moduli.size() ? cell(r.moduli[k] * 1e-6) : "");
    s << ',' << cell(r.final_stress * 1e-6) << ',' << cell(r.final_strain) << ','
      << (r.target_reached ? "true" : "false") << '\n';
  }
  return s.str();
}

int stiffest_row(const std::vector<SweepRow>& rows) {
  for (double SweepRow::*field : {&SweepRow::strain_4, &SweepRow::strain_2, &SweepRow::strain_1}) {
    bool all = !rows.empty();
    for (const SweepRow& r : rows) all = all && std::isfinite(r.*field);
    if (!all) continue;
    int best = 0;
    for (int k = 1; k < static_cast<int>(rows.size()); ++k)
      if (rows[k].*field < rows[best].*field) best = k;
    return best;
  }
  return -1;
}

void write_sweep_results(const std::vector<SweepRow>& rows, const std::filesystem::path& out,
                         const std::vector<std::filesystem::path>& run_dirs) {
  write_file_atomic(out / "sweep.csv", sweep_csv(rows));
  nlohmann::json j;
  const int best = stiffest_row(rows);
  j["stiffest_n"] = best >= 0 ? nlohmann::json(rows[best].n) : nlohmann::json(nullptr);
  j["stiffest_rule"] = "smallest strain at 4 MPa (else 2, 1 MPa)";
  j["lab_result"] = "n = 0.4 stiffest (source study)";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SweepRow& r = rows[k];
    nlohmann::json m;
    for (std::size_t i = 0; i < r.moduli.size(); ++i)
      m[r.intervals[i]] =
          std::isfinite(r.moduli[i]) ? nlohmann::json(r.moduli[i] * 1e-6) : nlohmann::json(nullptr);
    auto num = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    j["runs"].push_back({{"n", r.n},
                         {"folder", run_dirs[k].filename().string()},
                         {"porosity", num(r.porosity)},
                         {"dry_density_kg_m3", num(r.dry_density)},
                         {"strain_at_MPa",
                          {{"1", num(r.strain_1)}, {"2", num(r.strain_2)}, {"4", num(r.strain_4)}}},
                         {"moduli_MPa", m},
                         {"target_reached", r.target_reached}});
  }
  write_file_atomic(out / "sweep.json", j.dump(2) + "\n");

  // All curves in one plot (read back from each run's stress_strain.csv).
  static const std::array<int, 3> kColours[] = {{31, 119, 180},  {214, 39, 40},  {44, 160, 44},
                                                {148, 103, 189}, {255, 127, 14}, {23, 190, 207},
                                                {140, 86, 75},   {127, 127, 127}};
  std::vector<PlotSeries> curves, moduli;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    PlotSeries s;
    char name[32];
    std::snprintf(name, sizeof name, "n = %g", rows[k].n);
    s.name = name;
    s.rgb = kColours[k % 8];
    std::ifstream in(run_dirs[k] / "stress_strain.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      std::string c;
      std::vector<double> v;
      while (std::getline(ls, c, ',')) v.push_back(std::atof(c.c_str()));
      if (v.size() > 4) {
        s.x.push_back(v[3]);
        s.y.push_back(v[4]);
      }
    }
    curves.push_back(s);
  }
  write_line_plot(out / "sweep_curves.png", "Stress-strain curves by grading exponent n",
                  "strain [-]", "stress [MPa]", curves);
  std::size_t nm = 0;
  for (const SweepRow& r : rows) nm = std::max(nm, r.moduli.size());
  for (std::size_t i = 0; i < nm; ++i) {
    PlotSeries s;
    s.name =
        "Es interval " + std::to_string(i + 1) +
        (rows.empty() || i >= rows[0].intervals.size() ? "" : " (" + rows[0].intervals[i] + ")");
    s.rgb = kColours[i % 8];
    s.markers = true;
    for (const SweepRow& r : rows) {
      s.x.push_back(r.n);
      s.y.push_back(i < r.moduli.size() ? r.moduli[i] * 1e-6 : kNaN);
    }
    moduli.push_back(s);
  }
  write_line_plot(out / "sweep_moduli.png", "Compression modulus per stress interval",
                  "grading exponent n", "Es [MPa]", moduli);
}

}  // namespace pipelines

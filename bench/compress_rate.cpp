// Rate study (issue 13 item 6): does the compression curve depend on the platen speed we run?
// One bed of CONFIG is deposited once and loaded twice from the same state: at
// compression.rate and at FACTOR x that rate (default 0.5, half). Prints the strain of each
// curve at the analysis stresses (analysis.stresses; the study's 0.1 / 1.1 / 1.78 / 3.7 MPa
// for the n04 samples), their difference, the stress drops of each curve, and the wall times,
// as key=value lines. Not a test: a 2 kg run takes tens of minutes.
// The strains are printed twice: from the curve's own zero (seating, compression.seating_stress)
// and re-zeroed where each curve first reaches --rezero (default 0.02 MPa), which separates the
// platen's first settling of the bed's rough top (a few grains) from the bed's response.
//
// Usage: bench_compress_rate [CONFIG] [--factor F] [--seed N] [--set KEY=VALUE ...] [--csv DIR]
//                            [--rezero MPA]
//   CONFIG defaults to samples/compress/n04.toml; --csv writes fast.csv and slow.csv (strain,
//   stress_MPa, floor_stress_MPa) into DIR. Threads: OMP_NUM_THREADS.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pipelines/common/config.hpp"
#include "pipelines/common/progress.hpp"
#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/compression.hpp"

namespace fs = std::filesystem;
using namespace pipelines;

namespace {

void write_curve(const fs::path& file, const std::vector<CurvePoint>& curve) {
  std::ofstream f(file);
  f << "strain,stress_MPa,floor_stress_MPa\n";
  for (const CurvePoint& p : curve)
    f << p.strain << ',' << p.stress * 1e-6 << ',' << p.stress_bottom * 1e-6 << '\n';
  if (!f) throw std::runtime_error(file.string() + ": cannot write");
}

void print_drops(const char* name, const std::vector<CurvePoint>& curve) {
  const auto drops = reported_stress_drops(curve);
  std::printf("%s_stress_drops=%zu\n", name, drops.size());
  for (const StressDrop& d : drops)
    std::printf("  %s drop: strain %.4f-%.4f, %.3f -> %.3f MPa (floor %.3f -> %.3f MPa)\n", name,
                d.strain_peak, d.strain_low, d.stress_peak * 1e-6, d.stress_low * 1e-6,
                d.floor_stress_peak * 1e-6, d.floor_stress_low * 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    fs::path config = "samples/compress/n04.toml";
    double factor = 0.5;
    std::uint64_t seed = 20240611;
    std::vector<std::string> set;
    fs::path csv;
    double rezero = 0.02e6;  // [Pa]
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--factor")
        factor = std::stod(value());
      else if (a == "--seed")
        seed = std::stoull(value());
      else if (a == "--set")
        set.push_back(value());
      else if (a == "--csv")
        csv = value();
      else if (a == "--rezero")
        rezero = std::stod(value()) * 1e6;
      else if (!a.empty() && a[0] == '-')
        throw std::runtime_error("unknown option " + a);
      else
        config = a;
    }
    if (!(factor > 0 && factor < 1)) throw std::runtime_error("--factor must be in (0, 1)");
    if (!(rezero > 0)) throw std::runtime_error("--rezero must be > 0 MPa");
    CompressSpec spec = read_compress_spec(Config::load(config, set));
    spec.output.vtk = false;
    spec.output.plots = false;
    std::vector<double> stresses = spec.analysis.stresses;
    if (stresses.empty())
      stresses = {0.25 * spec.loading.target_stress, 0.5 * spec.loading.target_stress,
                  0.75 * spec.loading.target_stress};
    const auto t0 = std::chrono::steady_clock::now();
    const DepositedBed bed = deposit_bed(spec, seed);
    const double t_dep = seconds_since(t0);
    std::printf("config=%s\nparticles=%zu\ndeposition_wall_s=%.1f\n", config.string().c_str(),
                bed.run.particles.particles.size(), t_dep);
    std::fflush(stdout);
    const double rate = spec.loading.rate;
    const auto t1 = std::chrono::steady_clock::now();
    const CompressionRun fast = load_bed(bed, spec);
    const double t_fast = seconds_since(t1);
    spec.loading.rate = factor * rate;
    const auto t2 = std::chrono::steady_clock::now();
    const CompressionRun slow = load_bed(bed, spec);
    const double t_slow = seconds_since(t2);
    std::printf(
        "rate_fast_m_s=%g\nrate_slow_m_s=%g\nload_wall_fast_s=%.1f\nload_wall_slow_s=%.1f\n", rate,
        factor * rate, t_fast, t_slow);
    std::printf("final_strain_fast=%.4f\nfinal_strain_slow=%.4f\n", fast.curve.back().strain,
                slow.curve.back().strain);
    double worst = 0;
    for (double s : stresses) {
      const double ef = strain_at_stress(fast.curve, s), es = strain_at_stress(slow.curve, s);
      std::printf("at_%gMPa: strain_fast=%.4f strain_slow=%.4f difference=%+.4f\n", s * 1e-6, ef,
                  es, es - ef);
      worst = std::max(worst, std::abs(es - ef));
    }
    std::printf("max_abs_strain_difference=%.4f\n", worst);
    const double zf = strain_at_stress(fast.curve, rezero),
                 zs = strain_at_stress(slow.curve, rezero);
    std::printf("rezero_MPa=%g\nrezero_strain_fast=%.4f\nrezero_strain_slow=%.4f\n", rezero * 1e-6,
                zf, zs);
    double worst_rezeroed = 0;
    for (double s : stresses) {
      const double ef = strain_at_stress(fast.curve, s) - zf;
      const double es = strain_at_stress(slow.curve, s) - zs;
      std::printf("rezeroed_at_%gMPa: strain_fast=%.4f strain_slow=%.4f difference=%+.4f\n",
                  s * 1e-6, ef, es, es - ef);
      worst_rezeroed = std::max(worst_rezeroed, std::abs(es - ef));
    }
    std::printf("max_abs_rezeroed_difference=%.4f\n", worst_rezeroed);
    print_drops("fast", fast.curve);
    print_drops("slow", slow.curve);
    if (!csv.empty()) {
      fs::create_directories(csv);
      write_curve(csv / "fast.csv", fast.curve);
      write_curve(csv / "slow.csv", slow.curve);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_compress_rate: %s\n", e.what());
    return 2;
  }
}

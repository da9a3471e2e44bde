// Whole-run tests of the compression test. Slow (tens of seconds): their names end in Slow
// and ctest labels them `slow`.
#include "pipelines/compress/compression.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/compress_report.hpp"
#include "pipelines/compress/compress_summary.hpp"
#include "pipelines/compress/stress_program.hpp"
#include "tests/pipelines/compress/synthetic_run.hpp"

namespace pipelines {
namespace {

CompressSpec spec_of(const std::string& sample, const std::vector<std::string>& overrides) {
  const Config cfg =
      Config::load(std::string(GANGUE_SOURCE_DIR) + "/samples/compress/" + sample, overrides);
  return read_compress_spec(cfg);
}

// The CI sample: stress rises overall, porosity falls, force chains rise with stress, strong
// chains are a minority; results (CSV, summary, plots, VTK) are written and VTK loads them.
TEST(Compression, CiSamplePhysicsAndOutputsSlow) {
  const CompressSpec spec = spec_of("ci.toml", {});
  const CompressionRun run = run_compression(spec, 20240611);
  ASSERT_TRUE(run.target_reached) << run.stop_reason;
  ASSERT_GT(run.curve.size(), 20u);
  // Stress rises overall: once the platen has seated (stress above 10 % of the final one),
  // the mean stress of each tenth of the remaining rows is above that of the previous one,
  // but for stick-slip: angular clumps (clump/'s prisms, sheets, cones) let a force chain
  // buckle now and then (the 12-sphere CI sample drops 7 % of the final stress once, at
  // ~0.7 MPa), so a tenth may fall below the previous by at most 15 % of the final stress;
  // the last tenth is the highest.
  std::size_t start = 0;
  while (run.curve[start].stress < 0.1 * run.curve.back().stress) ++start;
  const std::size_t n = run.curve.size() - start;
  const double final_stress = run.curve.back().stress;
  double prev = -1, highest = -1, last = 0;
  for (int part = 0; part < 10; ++part) {
    double sum = 0;
    int cnt = 0;
    for (std::size_t k = start + part * n / 10; k < start + (part + 1) * n / 10; ++k, ++cnt)
      sum += run.curve[k].stress;
    const double mean = sum / std::max(cnt, 1);
    EXPECT_GT(mean, prev - 0.15 * final_stress) << "tenth " << part;
    prev = mean;
    highest = std::max(highest, mean);
    last = mean;
  }
  EXPECT_EQ(last, highest);
  EXPECT_LT(run.curve.back().porosity, run.curve.front().porosity);
  EXPECT_GT(run.bed.porosity, 0.3);
  EXPECT_LT(run.bed.porosity, 0.6);
  // One bed height: the curve starts at strain 0 with the bed's porosity (the mean surface,
  // H0 = bed height) when the platen first carries the seating stress, and porosity never
  // rises while the platen goes down. Noise allowed: 1e-12 (rounding only; H = H0 (1 - strain)
  // and the platen moves at constant speed).
  EXPECT_DOUBLE_EQ(run.initial_height, run.bed.height);
  EXPECT_LT(run.bed.height, run.bed.top_max);
  EXPECT_EQ(run.curve.front().strain, 0.0);
  EXPECT_GE(run.curve.front().stress, spec.loading.seating_stress);
  EXPECT_NEAR(run.curve.front().porosity, run.bed.porosity, 1e-12);
  for (std::size_t k = 1; k < run.curve.size(); ++k)
    ASSERT_LE(run.curve[k].porosity, run.curve[k - 1].porosity + 1e-12) << "row " << k;
  // The platen's approach before it carried load is not strain.
  EXPECT_GT(run.bed.top_max - run.seating_z, 0.0);
  // Seated more than 5 % of H0 above the mean surface (protruding grains carry the platen
  // first): a warning says so, and only then.
  const bool high_seat = run.seating_z - run.bed.height > 0.05 * run.initial_height;
  const bool warned =
      std::any_of(run.warnings.begin(), run.warnings.end(), [](const std::string& w) {
        return w.find("above the bed's mean surface") != std::string::npos;
      });
  EXPECT_EQ(warned, high_seat) << "seated " << (run.seating_z - run.bed.height) * 1e3
                               << " mm above the mean surface, H0 " << run.initial_height * 1e3;

  const std::filesystem::path out = std::filesystem::temp_directory_path() / "pipes_ci_test";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const CompressReport rep = write_compress_results(spec, run, "ci.toml", out);
  ASSERT_GE(rep.micro.size(), 3u);
  {  // summary.json: approach + seating height over the mean surface = highest top - H0
    const CompressSummary sum = read_compress_summary(out / "summary.json");
    EXPECT_NEAR(sum.loading.approach_mm + sum.loading.seated_above_mean_mm,
                sum.bed.top_max_mm - sum.bed.height_mm, 1e-9);
  }
  // Force chains rise with stress from the first loaded state to the final one; strong
  // chains (> 1/3 of the maximum force) are a minority.
  const MicroState* first_loaded = nullptr;
  for (const MicroState& m : rep.micro)
    if (m.stress > 0.1 * run.curve.back().stress) {
      first_loaded = &m;
      break;
    }
  ASSERT_NE(first_loaded, nullptr);
  EXPECT_GT(rep.micro.back().chains, first_loaded->chains);
  EXPECT_GT(rep.micro.back().max_force, first_loaded->max_force);
  for (const MicroState& m : rep.micro) EXPECT_LT(m.strong, m.chains / 2) << m.label;

  for (const char* f : {"stress_strain.csv", "summary.json", "stress_strain.png",
                        "trajectories.png", "particles.pvd", "contacts.pvd", "walls.pvd",
                        "animation_particles.pvd", "animation_walls.pvd"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;

  // VTK's own XML reader loads the series with the right point counts.
  const std::string py = testing::python_with_vtk();
  if (py.empty()) GTEST_SKIP() << "python3 with vtk (python3-vtk9) missing";
  const std::filesystem::path script = out / "check.py";
  {
    std::ofstream py(script);
    py << "import sys, vtk\n"
          "r = vtk.vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1] + '/vtk/particles_000.vtp'); "
          "r.Update()\n"
          "p = r.GetOutput(); assert p.GetPointData().GetArray('body_id') is not None\n"
          "assert p.GetPointData().GetArray('resultant_force').GetNumberOfComponents() == 3\n"
          "c = vtk.vtkXMLPolyDataReader(); c.SetFileName(sys.argv[1] + '/vtk/contacts_000.vtp'); "
          "c.Update()\n"
          "w = vtk.vtkXMLPolyDataReader(); w.SetFileName(sys.argv[1] + '/vtk/walls_000.vtp'); "
          "w.Update()\n"
          "d = vtk.vtkPVDReader() if hasattr(vtk, 'vtkPVDReader') else None\n"
          "print(p.GetNumberOfPoints(), c.GetOutput().GetNumberOfCells(), "
          "w.GetOutput().GetNumberOfCells())\n";
  }
  const std::string cmd =
      py + " " + script.string() + " " + out.string() + " > " + (out / "vtk.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream res(out / "vtk.txt");
  long points = 0, lines = 0, polys = 0;
  res >> points >> lines >> polys;
  EXPECT_EQ(points, run.n_spheres);
  EXPECT_GT(lines, 0);
  EXPECT_EQ(polys, 2 + 48);
  std::filesystem::remove_all(out);
}

// Forces and motion as the study shows them (issue 13, item 4), on the CI sample, run once for
// the three tests below (tracked paths sampled every 400 steps).
class CiSampleMotion : public ::testing::Test {
 protected:
  static constexpr long kInterval = 400;
  static void SetUpTestSuite() {
    spec_ = new CompressSpec(spec_of("ci.toml", {"analysis.trajectory_interval_steps=400",
                                                 "output.plots=false", "output.vtk=false"}));
    run_ = new CompressionRun(run_compression(*spec_, 20240611));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete spec_;
  }
  static CompressSpec* spec_;
  static CompressionRun* run_;
};
CompressSpec* CiSampleMotion::spec_ = nullptr;
CompressionRun* CiSampleMotion::run_ = nullptr;

// Σ |F| >= |Σ F| for every particle of every stored state, equal for a particle with one
// contact; at the final state the force through the particles (Σ |F|) far exceeds what is
// left unbalanced (|Σ F|, about the weight at rest), and it grew with the load.
TEST_F(CiSampleMotion, MagnitudeSumBoundsTheVectorSumForEveryParticleSlow) {
  const CompressionRun& run = *run_;
  ASSERT_TRUE(run.target_reached) << run.stop_reason;
  long single = 0;
  for (const StateSnapshot& s : run.snapshots) {
    const ParticleForces pf = particle_forces(s.contacts, static_cast<int>(s.body_pos.size()));
    for (std::size_t b = 0; b < s.body_pos.size(); ++b) {
      const double vec = dem::norm(pf.resultant[b]), mag = pf.magnitude_sum[b];
      ASSERT_GE(mag, vec * (1 - 1e-12)) << s.label << " particle " << b;
      if (pf.contacts[b] == 1) {
        ++single;
        ASSERT_NEAR(mag, vec, 1e-12 * mag) << s.label << " particle " << b;
      }
      // The resultant of a snapshot is this vector sum.
      ASSERT_NEAR(dem::norm(s.body_contact_force[b] - pf.resultant[b]), 0.0, 1e-9 * (1 + mag));
    }
  }
  EXPECT_GT(single, 0) << "no particle with exactly one contact: the equality is untested";
  const StateSnapshot& first = run.snapshots.front();
  const StateSnapshot& last = run.snapshots.back();
  const MicroState m0 = analyse_state(first, run, 1.0 / 3.0, 4);
  const MicroState m1 = analyse_state(last, run, 1.0 / 3.0, 4);
  EXPECT_GT(m1.particle_magnitude_sum_mean, 10 * m1.particle_resultant_mean);
  EXPECT_GT(m1.particle_magnitude_sum_max, 2 * m0.particle_magnitude_sum_max);
}

// Paths are sampled every configured interval from seating (the curve's first row) to the
// final row, the same particles at every sample, and are continuous: between two samples a
// particle moves at most its largest speed over them times the interval (5 % for the
// half-step velocity the position is drifted with, velocity Verlet). trajectories.csv has a
// row per sample.
TEST_F(CiSampleMotion, TrajectoriesAreSampledEveryIntervalAndContinuousSlow) {
  const CompressionRun& run = *run_;
  const std::size_t n = run.tracked.size();
  ASSERT_GT(n, 5u);
  ASSERT_LE(n, static_cast<std::size_t>(spec_->analysis.trajectory_particles));
  ASSERT_EQ(run.trajectory.size() % n, 0u);
  const std::size_t samples = run.trajectory.size() / n;
  ASSERT_GT(samples, 10u);
  EXPECT_EQ(run.trajectory_interval, kInterval);
  EXPECT_EQ(run.trajectory.front().step, run.curve.front().step);
  EXPECT_EQ(run.trajectory.back().step, run.curve.back().step);
  double max_jump_ratio = 0;
  for (std::size_t k = 1; k < samples; ++k)
    for (std::size_t p = 0; p < n; ++p) {
      const TrajectorySample& a = run.trajectory[(k - 1) * n + p];
      const TrajectorySample& b = run.trajectory[k * n + p];
      ASSERT_EQ(b.body, run.tracked[p]);
      ASSERT_EQ(a.body, b.body);
      const long gap = b.step - a.step;
      if (k + 1 < samples)
        ASSERT_EQ(gap, kInterval) << "sample " << k;
      else
        ASSERT_TRUE(gap > 0 && gap <= kInterval) << "last gap " << gap;
      ASSERT_NEAR(b.time - a.time, gap * run.dt, 1e-9 * b.time);
      const double jump = dem::norm(b.position - a.position);
      const double bound = b.max_speed * gap * run.dt;
      ASSERT_LE(jump, 1.05 * bound + 1e-12) << "particle " << b.body << " sample " << k;
      if (bound > 0) max_jump_ratio = std::max(max_jump_ratio, jump / bound);
    }
  EXPECT_GT(max_jump_ratio, 0.0);
  // Spread over the bed height: tracked particles start in each third.
  const TrackedMotion m = tracked_motion(run.trajectory, run.initial_height);
  for (int t = 0; t < 3; ++t) EXPECT_GT(m.count[t], 0) << "third " << t;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "pipes_ci_trajectories.csv";
  write_trajectories_csv(file, run);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("particle_id,step,time_s,strain,x_m,y_m,z_m,", 0), 0u) << line;
  std::size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, run.trajectory.size());
  std::filesystem::remove(file);
}

// Under the platen the upper third of the bed moves more than the lower third (the study:
// 37.8 mm against 4 mm), for the tracked particles and for all of them.
TEST_F(CiSampleMotion, UpperThirdMovesMoreThanLowerThirdSlow) {
  const CompressionRun& run = *run_;
  const TrackedMotion m = tracked_motion(run.trajectory, run.initial_height);
  ASSERT_GT(m.count[0], 0);
  ASSERT_GT(m.count[2], 0);
  EXPECT_GT(m.mean_displacement[2], m.mean_displacement[0]);
  EXPECT_GT(m.max_displacement[2], m.max_displacement[0]);
  EXPECT_LT(m.mean_vertical_displacement[2], 0.0) << "the upper third goes down";
  const CompressSummary s =
      make_compress_summary(*spec_, run, analyse_macro(run.curve, {}, 4), {}, {}, "ci.toml");
  ASSERT_TRUE(s.motion_range.has_value());
  EXPECT_GT(s.motion_range->all_mean_displacement_mm[2],
            s.motion_range->all_mean_displacement_mm[0]);
  EXPECT_EQ(s.motion_range->particles, static_cast<long>(run.tracked.size()));
}

// The study's indenter: a platen of half the drum's diameter. Its stress is its force over
// its own area (a quarter of the drum's); the floor carries that force plus the weight, less
// what the drum wall takes by friction, over the whole section.
TEST(Compression, IndenterStressIsItsForceOverItsAreaSlow) {
  const CompressSpec spec = spec_of(
      "ci.toml",
      {"sample.mass=\"0.02 kg\"", "drum.diameter=\"30 mm\"", "grading.d_max=\"8 mm\"",
       "grading.sieves=[\"4 mm\",\"8 mm\"]", "grading.cutoff=\"5 mm\"", "shapes.ratio=[1,0,0,0,0]",
       "deposition.settle_speed=\"0.02 m/s\"", "compression.rate=\"0.2 m/s\"",
       "compression.target_stress=\"0.5 MPa\"", "compression.platen_diameter=\"15 mm\"",
       "analysis.stresses=[]", "output.plots=false", "output.vtk=false"});
  const CompressionRun run = run_compression(spec, 7);
  ASSERT_TRUE(run.target_reached) << run.stop_reason;
  EXPECT_DOUBLE_EQ(run.platen_radius, 0.0075);
  EXPECT_NEAR(run.platen_area, run.area / 4, 1e-15);
  const CurvePoint& last = run.curve.back();
  const double f_platen = last.stress * run.platen_area;
  const double f_floor = last.stress_bottom * run.area;
  const double weight = run.particles.mass * 9.81;
  EXPECT_LE(f_floor, 1.05 * (f_platen + weight)) << "the floor cannot carry more than is put on";
  EXPECT_GT(f_floor, 0.3 * f_platen) << "most of the indenter's force reaches the floor";
  EXPECT_LT(last.stress_bottom, 0.5 * last.stress) << "the floor stress is spread over 4x the area";
}

/// The highest row stress of a curve before its first skeleton collapse (a row below 85 % of
/// the running maximum, once that maximum is past 20 % of `target` [Pa]); its maximum if none.
double stress_before_first_drop(const std::vector<CurvePoint>& c, double target) {
  double peak = 0;
  for (const CurvePoint& p : c) {
    if (peak > 0.2 * target && p.stress < 0.85 * peak) break;
    peak = std::max(peak, p.stress);
  }
  return peak;
}

// Quasi-static check: halving the platen rate on the same deposited bed changes the strain at
// 40-100 % of the target stress by less than 0.01 absolute (or 10 % relative), on the mean of
// three beds. The seating phase below ~25 % of the target is rate-sensitive in so small a
// sample (measured: 0.053 vs 0.066 at 0.25 MPa) and is not checked; see docs/compress.md. A
// skeleton collapse (stress drop) in a bed of this size comes at a chaotic moment, and one
// bed's pair of curves differs by a round-off's worth of luck: with the SIMD pair kernel, the
// same bed and the half rate dropped from 0.97 to 0.55 MPa at strain 0.040 while the full
// rate went on to 1 MPa at 0.034 with no drop; after the wall contacts went through the SIMD
// law too, seed 7's pair differed by 0.011-0.012 at 0.4-0.5 MPa and collapsed at 0.57 MPa. So
// each bed's pair is compared only below its first drop, a rate effect (the same sign on
// every bed) is told from that luck by the mean difference over the beds, and at least three
// levels must be compared on two beds or more.
TEST(Compression, HalvingTheRateBarelyChangesTheCurveSlow) {
  CompressSpec spec =
      spec_of("ci.toml",
              {"sample.mass=\"0.08 kg\"", "drum.diameter=\"40 mm\"", "grading.d_max=\"12 mm\"",
               "grading.sieves=[\"3 mm\",\"6 mm\",\"9 mm\",\"12 mm\"]", "grading.cutoff=\"5 mm\"",
               "compression.target_stress=\"1 MPa\"", "analysis.stresses=[]"});
  const double target = spec.loading.target_stress;
  const std::vector<double> levels{0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  std::vector<std::vector<double>> diff(levels.size());  // fast - slow, per level, per bed
  std::vector<std::vector<double>> slow_strain(levels.size());
  const double rate = spec.loading.rate;
  for (std::uint64_t seed : {7, 8, 9}) {
    spec.loading.rate = rate;
    const DepositedBed bed = deposit_bed(spec, seed);
    const CompressionRun fast = load_bed(bed, spec);
    spec.loading.rate = 0.5 * rate;
    const CompressionRun slow = load_bed(bed, spec);
    ASSERT_TRUE(fast.target_reached && slow.target_reached) << "seed " << seed;
    const double intact = std::min(stress_before_first_drop(fast.curve, target),
                                   stress_before_first_drop(slow.curve, target));
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const double st = levels[l] * target;
      if (st > intact) break;
      const double ef = strain_at_stress(fast.curve, st), es = strain_at_stress(slow.curve, st);
      diff[l].push_back(ef - es);
      slow_strain[l].push_back(es);
      std::printf("seed %d, %.2f MPa: strain %.4f (rate) vs %.4f (half rate)\n", int(seed),
                  st * 1e-6, ef, es);
    }
  }
  int compared = 0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    if (diff[l].size() < 2) continue;
    double mean = 0, es = 0;
    for (std::size_t k = 0; k < diff[l].size(); ++k) {
      mean += diff[l][k] / diff[l].size();
      es += slow_strain[l][k] / diff[l].size();
    }
    EXPECT_LT(std::abs(mean), std::max(0.01, 0.1 * es))
        << "at " << levels[l] * target * 1e-6 << " MPa, mean over " << diff[l].size()
        << " beds: " << mean;
    ++compared;
  }
  EXPECT_GE(compared, 3) << "too many curves collapsed early";
}

// Stress control on a reduced CI sample (0.02 kg in a 30 mm drum): the servo platen jumps to
// 0.3 MPa and holds it; at rest (the last quarter of the hold) the mean platen stress is the
// set one within 1 %, and the rows of the hold end inside the 1 % band.
TEST(Compression, StressControlHoldsTheSetStressAtRestSlow) {
  CompressSpec spec = spec_of(
      "ci.toml",
      {"sample.mass=\"0.02 kg\"", "drum.diameter=\"30 mm\"", "grading.d_max=\"8 mm\"",
       "grading.sieves=[\"4 mm\",\"8 mm\"]", "grading.cutoff=\"5 mm\"", "shapes.ratio=[1,0,0,0,0]",
       "deposition.settle_speed=\"0.02 m/s\"", "compression.rate=\"0.2 m/s\"",
       "analysis.stresses=[\"0.2 MPa\"]", "output.plots=false", "output.vtk=false"});
  spec.loading.control = LoadControl::kStress;
  spec.loading.program = {{0.3e6, 0.04, 0.0}};
  validate(spec);
  const CompressionRun run = run_compression(spec, 7);
  ASSERT_TRUE(run.target_reached) << run.stop_reason;
  EXPECT_TRUE(run.stress_controlled);
  for (std::size_t k = 1; k < run.curve.size(); ++k)
    ASSERT_DOUBLE_EQ(run.curve[k].target_stress, 0.3e6) << "row " << k;
  const std::vector<HoldStats> h = hold_statistics(spec.loading.program, run.curve);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_TRUE(h[0].complete);
  EXPECT_LT(std::abs(h[0].error_percent), 1.0) << "mean at rest " << h[0].mean_stress;
  EXPECT_TRUE(std::isfinite(h[0].settling_time)) << "never settled within 1 %";
  EXPECT_GE(h[0].overshoot_percent, 0.0);
  EXPECT_GE(h[0].creep_strain, 0.0) << "the bed creeps in, not out";
  // The micro-analysis state at 0.2 MPa was taken on the way up.
  bool at_stress = false;
  for (const StateSnapshot& st : run.snapshots) at_stress |= st.label == "stress 0.2 MPa";
  EXPECT_TRUE(at_stress);
}

}  // namespace
}  // namespace pipelines

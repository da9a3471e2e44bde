#include "pipelines/compress/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace pipelines {
namespace {

std::vector<CurvePoint> curve_from(const std::vector<double>& e, const std::vector<double>& s) {
  std::vector<CurvePoint> c(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    c[k].strain = e[k];
    c[k].stress = s[k];
  }
  return c;
}

TEST(Analysis, StrainAtStressInterpolatesTheFirstCrossing) {
  const auto c = curve_from({0, 0.1, 0.2}, {0, 1e6, 3e6});
  EXPECT_NEAR(strain_at_stress(c, 2e6), 0.15, 1e-12);
  EXPECT_TRUE(std::isnan(strain_at_stress(c, 4e6)));
}

TEST(Analysis, PiecewiseFitFindsKnownBreakpoints) {
  // Slopes 0.1, 10, 40, 80, 200 MPa with breaks at strain 0.05, 0.08, 0.12, 0.16.
  std::vector<double> x, y;
  double s = 0;
  const double br[] = {0.05, 0.08, 0.12, 0.16}, slope[] = {0.1e6, 10e6, 40e6, 80e6, 200e6};
  for (int k = 0; k <= 400; ++k) {
    const double e = k * 0.0005;
    x.push_back(e);
    int seg = 0;
    while (seg < 4 && e > br[seg] + 1e-12) ++seg;
    if (k > 0) s += slope[seg] * 0.0005;
    y.push_back(s);
  }
  const std::vector<std::size_t> b = piecewise_breakpoints(x, y, 4);
  ASSERT_EQ(b.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(x[b[k]], br[k], 0.0031) << k;
}

TEST(Analysis, ModuliOverIntervalsAndExperimentError) {
  // Linear at 50 MPa: every interval modulus is 50 MPa.
  std::vector<double> e, s;
  for (int k = 0; k <= 100; ++k) {
    e.push_back(k * 0.001);
    s.push_back(k * 0.001 * 50e6);
  }
  const auto c = curve_from(e, s);
  const MacroAnalysis m = analyse_macro(c, {1e6, 4e6}, 4);
  ASSERT_EQ(m.moduli.size(), 3u);
  for (const ModulusInterval& iv : m.moduli) EXPECT_NEAR(iv.modulus, 50e6, 1e3);
  EXPECT_NEAR(m.moduli[2].stress_hi, 5e6, 1);
  // A measured curve 10 % stiffer in strain terms: E_R = |e_p - e_n| / e_p.
  const ExperimentComparison x = compare_with_experiment(c, {{1e6, 0.025}, {2e6, 0.05}});
  EXPECT_NEAR(x.relative_error[0], 0.2, 1e-9);
  EXPECT_NEAR(x.relative_error[1], 0.2, 1e-9);
  EXPECT_NEAR(x.mean_error, 0.2, 1e-9);
}

TEST(Analysis, ReadsExperimentalCsvAndNamesBadLines) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "pipes_exp_test.csv";
  {
    std::ofstream o(f);
    o << "stress_MPa,strain\n0.1,0.046\n1.1,0.078\n";
  }
  const auto v = read_experimental_csv(f);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[1].first, 1.1e6, 1e-6);
  {
    std::ofstream o(f);
    o << "stress_MPa,strain\n0.1,abc\n";
  }
  try {
    read_experimental_csv(f);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

TEST(Analysis, RotationAngleOfAQuarterTurn) {
  const dem::Quat a{}, b = dem::quat_from_rotation_vector({0, 0, M_PI / 2});
  EXPECT_NEAR(rotation_angle(a, b), M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace pipelines

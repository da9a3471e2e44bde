#include "pipelines/repose/repose.hpp"

#include <gtest/gtest.h>

#include "pipelines/repose/repose_spec.hpp"
#include "tests/pipelines/test_util.hpp"

namespace pipelines {
namespace {

std::string ci_text() { return test_util::source_text("samples/repose/ci.toml"); }

/// Expects read_repose_spec to refuse the CI sample with `override`, naming the override (the
/// value came from --set), the key and the value.
void expect_refused(const std::string& override, const std::string& key, const std::string& value) {
  test_util::expect_override_refused([](const Config& c) { read_repose_spec(c); }, ci_text(),
                                     "ci.toml", override, key, value);
}

TEST(ReposeSpec, TheCiSampleReadsWithTheCompressSampleKeys) {
  const ReposeSpec s = read_repose_spec(Config::parse(ci_text(), "ci.toml"));
  EXPECT_DOUBLE_EQ(s.factory.target_mass, 0.3);
  EXPECT_DOUBLE_EQ(s.factory.grading.d_max, 0.016);
  EXPECT_DOUBLE_EQ(s.cylinder.diameter, 0.060);
  EXPECT_DOUBLE_EQ(s.cylinder.lift_speed, 0.1);
  EXPECT_DOUBLE_EQ(s.plate.sphere_diameter, 0.004);
  EXPECT_EQ(s.plate.material, s.particle_material);  // default: the sample's material
  EXPECT_EQ(s.angle.sectors, 8);
}

TEST(ReposeSpec, BadValuesAreRefusedNamingKeyAndValue) {
  expect_refused("cylinder.diameter=\"20 mm\"", "cylinder.diameter", "too small");
  expect_refused("cylinder.lift_speed=0", "cylinder.lift_speed", "0");
  expect_refused("cylinder.lift_speed=\"5 kg\"", "cylinder.lift_speed", "5 kg");
  expect_refused("cylinder.material=\"wood\"", "cylinder.material", "wood");
  expect_refused("plate.diameter=\"50 mm\"", "plate.diameter", "50 mm");
  expect_refused("plate.sphere_diameter=\"-1 mm\"", "plate.sphere_diameter", "-1 mm");
  expect_refused("rest.max_time=0", "rest.max_time", "0");
  expect_refused("angle.sectors=7", "angle.sectors", "7");
  expect_refused("angle.flank_low=0.9", "angle.flank_low", "0.9");
  expect_refused("angle.flank_high=1.5", "angle.flank_high", "1.5");
  expect_refused("grading.n=1.5", "grading.n", "1.5");  // the compress sample's rules
  expect_refused("deposition.settle_speed=0", "deposition.settle_speed", "0");
  expect_refused("drum.diameter=\"60 mm\"", "drum.diameter", "unknown");  // compress's, not ours
}

TEST(Repose, PlateIsAHexagonalLayerOfTouchingSpheresInsideItsDisc) {
  const double d = 0.004, D = 0.1;
  const std::vector<dem::Vec3> c = plate_centres(d, D);
  // Hexagonal packing covers pi/(2 sqrt 3) of the plane.
  const double expected =
      std::numbers::pi * 0.25 * (D - d) * (D - d) / (std::sqrt(3.0) / 2 * 1.001 * 1.001 * d * d);
  EXPECT_NEAR(double(c.size()), expected, 0.05 * expected);
  double closest = 1e300;
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_DOUBLE_EQ(c[i].z, 0.5 * d);
    EXPECT_LE(std::hypot(c[i].x, c[i].y) + 0.5 * d, 0.5 * D + 1e-12);
    for (std::size_t j = i + 1; j < c.size(); ++j)
      closest = std::min(closest, dem::norm(c[i] - c[j]));
  }
  EXPECT_NEAR(closest, 1.001 * d, 1e-12);  // touching within 0.1 %, never overlapping
}

/// The CI sample's run: the angle in a physical range, the heap on the plate, the phases in
/// order. ~60 s on one core.
TEST(Repose, CiSampleGivesAPhysicalAngleSlow) {
  const ReposeSpec spec = read_repose_spec(Config::parse(ci_text(), "ci.toml"));
  const ReposeRun run = run_repose(spec, 20240611);
  const HeapAngle& h = run.heap;
  EXPECT_EQ(h.angle_deg.n, spec.angle.sectors);
  EXPECT_GT(h.angle_deg.mean, 15.0);
  EXPECT_LT(h.angle_deg.mean, 50.0);
  EXPECT_GT(h.angle_deg.std, 0.0);
  EXPECT_LT(h.angle_deg.std, 15.0);
  EXPECT_GT(h.height, 0.01);
  EXPECT_LT(h.height, run.fill_height);  // the column slumped into a heap
  EXPECT_GT(h.radius.mean, 0.5 * spec.cylinder.diameter);
  EXPECT_LT(h.radius.mean, 0.5 * run.plate_diameter);  // the heap stands on the plate
  EXPECT_LT(run.fill_end, run.lift_end);
  EXPECT_LT(run.lift_end, run.rest_end);
  EXPECT_LT(run.rms_speed, spec.rest.settle_speed);
  EXPECT_EQ(run.sphere_pos.size(), static_cast<std::size_t>(run.particles.n_spheres));
}

/// Rolling friction holds the heap steeper: mu_r = 0.3 against 0 on the same sample.
TEST(Repose, RollingFrictionRaisesTheAngleSlow) {
  double angle[2];
  const double mu_r[2] = {0.0, 0.3};
  for (int k = 0; k < 2; ++k) {
    const std::string v = std::to_string(mu_r[k]);
    const ReposeSpec spec = read_repose_spec(Config::parse(
        ci_text(), "ci.toml",
        {"interactions.0.rolling_friction=" + v, "interactions.1.rolling_friction=" + v}));
    angle[k] = run_repose(spec, 20240611).heap.angle_deg.mean;
  }
  EXPECT_GT(angle[1], angle[0] + 3.0) << angle[0] << " vs " << angle[1];
}

}  // namespace
}  // namespace pipelines

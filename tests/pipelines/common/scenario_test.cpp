// Scenario keys of the DEM core's walls and particles (issue 14): cylinder face, wall mass,
// velocity program, servo platen, fixed particles, read, validated and built into a System.
#include "pipelines/common/scenario.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipelines/common/config.hpp"
#include "tests/pipelines/test_util.hpp"

namespace pipelines {
namespace {

const std::string kScenario = R"(
[simulation]
duration = "0.01 s"
output_interval = "0.01 s"
)" + test_util::kGangueOnAFloor +
                              R"(
[walls.platen]
type = "plane"
material = "gangue"
point = [0.0, 0.0, "20 mm"]
normal = [0.0, 0.0, -1.0]
radius = "15 mm"
mass = "0.5 kg"
servo_force = "20 N"
servo_max_speed = "0.05 m/s"

[walls.post]
type = "cylinder"
material = "gangue"
radius = "3 mm"
length = "40 mm"
side = "outer"
[[walls.post.program]]
until = "5 ms"
velocity = [0.0, 0.0, "0.1 m/s"]
[[walls.post.program]]
until = "8 ms"
velocity = [0.0, 0.0, 0.0]

[[spheres]]
radius = "2 mm"
material = "gangue"
position = ["8 mm", 0.0, "2 mm"]
fixed = true

[[spheres]]
radius = "2 mm"
material = "gangue"
position = ["8 mm", 0.0, "6.1 mm"]
)";

TEST(Scenario, WallAndParticleKeysOfTheCoreAreReadAndBuilt) {
  const Config cfg = Config::parse(kScenario, "s.toml", {});
  const DemScenario s = read_dem_scenario(cfg, 1);
  ASSERT_EQ(s.walls.size(), 3u);
  const dem::Wall& platen = s.walls[1];
  EXPECT_TRUE(platen.servo.enabled);
  EXPECT_DOUBLE_EQ(platen.servo.target_force, 20.0);
  EXPECT_DOUBLE_EQ(platen.servo.max_speed, 0.05);
  EXPECT_DOUBLE_EQ(platen.servo.relaxation, 0.5);
  EXPECT_DOUBLE_EQ(platen.mass, 0.5);
  const dem::Wall& post = s.walls[2];
  EXPECT_EQ(post.side, dem::CylinderSide::kOuter);
  ASSERT_EQ(post.program.size(), 2u);
  EXPECT_DOUBLE_EQ(post.program[0].until, 0.005);
  EXPECT_DOUBLE_EQ(post.program[0].velocity.z, 0.1);
  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_TRUE(s.spheres[0].fixed);
  EXPECT_FALSE(s.spheres[1].fixed);
  dem::System sys = build_system(s);
  EXPECT_TRUE(sys.body_fixed(0));
  sys.step(2000);
  EXPECT_EQ(sys.body_position()[0].z, 0.002);  // the fixed sphere stays
  EXPECT_GT(sys.walls()[2].point.z, 0.0);      // the post is lifted
}

TEST(Scenario, ThePairKernelIsChosenBySimulationPairKernel) {
  const Config plain = Config::parse("[simulation]\ndt_fraction = 0.2\n", "s.toml", {});
  EXPECT_EQ(read_settings(plain, "simulation").pair_kernel, dem::PairKernel::kBatch);  // default
  const Config scalar = Config::parse("[simulation]\npair_kernel = \"scalar\"\n", "s.toml", {});
  EXPECT_EQ(read_settings(scalar, "simulation").pair_kernel, dem::PairKernel::kScalar);
  const Config bad = Config::parse("[simulation]\npair_kernel = \"simd\"\n", "s.toml", {});
  try {
    read_settings(bad, "simulation");
    FAIL() << "\"simd\" was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.pair_kernel"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("s.toml"), std::string::npos) << e.what();
  }
}

TEST(Scenario, ABadCylinderSideIsRefusedNamingTheKey) {
  std::string text = kScenario;
  text.replace(text.find("side = \"outer\""), 14, "side = \"outr\"");
  const Config cfg = Config::parse(text, "s.toml", {});
  try {
    read_dem_scenario(cfg, 1);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("walls.post.side"), std::string::npos) << e.what();
  }
}

/// The message of read_dem_scenario refusing kScenario with `overrides`.
std::string refusal(const std::string& text, const std::vector<std::string>& overrides) {
  try {
    read_dem_scenario(Config::parse(text, "s.toml", overrides), 1);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Scenario, ADiscsThicknessIsReadInLengthUnitsAndANegativeOneIsRefused) {
  const Config cfg = Config::parse(kScenario, "s.toml", {"walls.platen.thickness='10 mm'"});
  EXPECT_DOUBLE_EQ(read_dem_scenario(cfg, 1).walls[1].thickness, 0.01);
  EXPECT_DOUBLE_EQ(read_dem_scenario(Config::parse(kScenario, "s.toml", {}), 1).walls[1].thickness,
                   0.0);  // absent: a thin disc
  const std::string m = refusal(kScenario, {"walls.platen.thickness='-1 mm'"});
  EXPECT_NE(m.find("thickness"), std::string::npos) << m;
  EXPECT_NE(m.find("-0.001"), std::string::npos) << m;
}

TEST(Scenario, AWholeTableErrorCausedByAnOverrideNamesTheOverride) {
  // Issue 17: a rule across a table's keys broken by --set is the command line's fault.
  std::string m = refusal(kScenario, {"materials.gangue.poisson_ratio=0.7"});
  EXPECT_EQ(m.rfind("--set 'materials.gangue.poisson_ratio=0.7': [materials.gangue]", 0), 0u) << m;
  m = refusal(kScenario, {"walls.platen.servo_relaxation=2"});
  EXPECT_EQ(m.rfind("--set 'walls.platen.servo_relaxation=2': [walls.platen]", 0), 0u) << m;
  m = refusal(kScenario, {"interactions.0.restitution=0"});
  EXPECT_EQ(m.rfind("--set 'interactions.0.restitution=0': [[interactions]] #0", 0), 0u) << m;
  m = refusal(kScenario, {"spheres=[]"});
  EXPECT_EQ(m.rfind("--set 'spheres=[]': no particles", 0), 0u) << m;
  m = refusal(kScenario, {"materials={}"});
  EXPECT_EQ(m.rfind("--set 'materials={}': no [materials.NAME] table", 0), 0u) << m;
  // Two overrides inside the table are both named; an override elsewhere is not.
  m = refusal(kScenario, {"walls.platen.servo_relaxation=2", "walls.platen.mass='1 kg'",
                          "simulation.duration='0.02 s'"});
  EXPECT_EQ(m.rfind("--set 'walls.platen.mass='1 kg'', --set 'walls.platen.servo_relaxation=2'"
                    ": [walls.platen]",
                    0),
            0u)
      << m;
  // The same rule broken in the file names the file.
  std::string text = kScenario;
  text.replace(text.find("poisson_ratio = 0.19"), 20, "poisson_ratio = 0.70");
  m = refusal(text, {"simulation.duration='0.02 s'"});
  EXPECT_EQ(m.rfind("s.toml: [materials.gangue]", 0), 0u) << m;
}

}  // namespace
}  // namespace pipelines

#include "pipelines/compress/compress_spec.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "core/shape_library.hpp"
#include "tests/pipelines/test_util.hpp"

namespace pipelines {
namespace {

std::string sample_text() { return test_util::source_text("samples/compress/n04.toml"); }

/// Expects read_compress_spec to refuse the sample with `override`, naming the override (not
/// the file: the bad value is on the command line), the key and the value.
void expect_refused(const std::string& override, const std::string& key, const std::string& value) {
  test_util::expect_override_refused([](const Config& c) { read_compress_spec(c); }, sample_text(),
                                     "n04.toml", override, key, value);
}

TEST(CompressSpec, TheSampleReadsWithTheStudyDefaults) {
  const Config cfg = Config::parse(sample_text(), "n04.toml");
  const CompressSpec s = read_compress_spec(cfg);
  EXPECT_DOUBLE_EQ(s.factory.target_mass, 2.0);
  EXPECT_DOUBLE_EQ(s.factory.grading.n, 0.4);
  EXPECT_DOUBLE_EQ(s.loading.target_stress, 4.5e6);
  EXPECT_DOUBLE_EQ(s.drum.diameter, 0.120);
  EXPECT_DOUBLE_EQ(s.factory.shape_ratio[2], 2.3);
  EXPECT_DOUBLE_EQ(s.factory.density, 2700.0);
}

TEST(CompressSpec, BadInputIsRefusedNamingKeyAndValue) {
  expect_refused("grading.n=1.5", "grading.n", "1.5");
  expect_refused("grading.n=0", "grading.n", "0");
  expect_refused("grading.fines=\"lump\"", "grading.fines", "lump");
  expect_refused("shapes.sphere_below=\"-2 mm\"", "shapes.sphere_below", "-2 mm");
  expect_refused("grading.sieves=[\"20 mm\",\"10 mm\",\"30 mm\",\"40 mm\"]", "grading.sieves",
                 "out of order");
  expect_refused("shapes.ratio=[3,-1,2.3,1.5,2]", "shapes.ratio", "-1");
  expect_refused("shapes.ratio=[0,0,0,0,0]", "shapes.ratio", "zero");
  expect_refused("drum.diameter=\"60 mm\"", "drum.diameter", "too small");
  expect_refused("compression.rate=\"0.1 kg\"", "compression.rate", "0.1 kg");
  expect_refused("compression.frcition=1", "compression.frcition", "unknown");
  expect_refused("analysis.trajectory_interval_steps=0", "analysis.trajectory_interval_steps",
                 ">= 1");
  expect_refused("analysis.trajectory_particles=-3", "analysis.trajectory_particles", "-3");
  expect_refused("analysis.trajectory_particles=10000000000", "analysis.trajectory_particles",
                 "10000000000");
  expect_refused("analysis.trajectory_interval_steps=\"1 ms\"",
                 "analysis.trajectory_interval_steps", "1 ms");
  expect_refused("output.vtk_animation_strain=-0.01", "output.vtk_animation_strain", "-0.01");
  expect_refused("shapes.accuracy=1.2", "shapes.accuracy", "1.2");
  expect_refused("shapes.accuracy=-0.5", "shapes.accuracy", "-0.5");
}

TEST(CompressSpec, ShapesLibraryTakesTheLibrarysShapeRatio) {
  const auto lib = std::filesystem::temp_directory_path() / "pipes_spec_library.json";
  core::ShapeLibrary l;
  l.sieve_edges_mm = {0, 10, 20};
  l.shape_ratio = {0.1, 0.2, 0.3, 0.4, 0.0};
  std::ofstream(lib) << core::library_to_json(l);
  std::string text = sample_text();  // shapes.library instead of the sample's shapes.ratio
  text.replace(text.find("ratio = [3, 1.2"), 5, "#atio");
  const Config cfg = Config::parse(text, "n04.toml", {"shapes.library=\"" + lib.string() + "\""});
  const CompressSpec s = read_compress_spec(cfg);
  EXPECT_EQ(s.factory.shape_ratio, l.shape_ratio);
  std::ofstream(lib) << R"({"shape_ratio": [1, 2, 3, 4, 5]})";  // not a gangue library
  try {
    read_compress_spec(
        Config::parse(text, "n04.toml", {"shapes.library=\"" + lib.string() + "\""}));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("shapes.library"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gangue.shape.library/1"), std::string::npos);
  }
  std::filesystem::remove(lib);
}

}  // namespace
}  // namespace pipelines

namespace pipelines {
namespace {

TEST(CompressSpec, ValidateNamesTheKeyOfASpecMadeInCode) {
  CompressSpec s;
  EXPECT_NO_THROW(validate(s)) << "the struct defaults are a valid test";
  auto key_of = [](const CompressSpec& bad) -> std::string {
    try {
      validate(bad);
    } catch (const SpecError& e) {
      return e.key;
    }
    return "(accepted)";
  };
  CompressSpec a = s;
  a.loading.max_strain = 1.2;
  EXPECT_EQ(key_of(a), "compression.max_strain");
  CompressSpec b = s;
  b.factory.grading.d_max = 0.05;  // the last sieve stays 40 mm
  EXPECT_EQ(key_of(b), "grading.d_max");
  CompressSpec c = s;
  c.factory.shapes[2].flatness = 0;
  EXPECT_EQ(key_of(c), "shapes.sheet.flatness");
  CompressSpec d = s;
  d.deposition.min_time = 2.0;  // above max_time 1 s
  EXPECT_EQ(key_of(d), "deposition.min_time");
}

TEST(CompressSpec, AKeyLeftOutKeepsTheStructDefault) {
  const Config cfg = Config::parse(sample_text(), "n04.toml");
  const CompressSpec read = read_compress_spec(cfg);
  const CompressSpec def;
  // Keys n04.toml does not set: the reader's value is the struct's.
  EXPECT_EQ(read.factory.fill.min_radius_ratio, def.factory.fill.min_radius_ratio);
  EXPECT_EQ(read.analysis.height_bins, def.analysis.height_bins);
  EXPECT_EQ(read.checkpoint.wall_interval, def.checkpoint.wall_interval);
  EXPECT_EQ(read.deposition.fill_height, def.deposition.fill_height);
}

}  // namespace
}  // namespace pipelines

namespace pipelines {
namespace {

TEST(CompressSpec, TheStudysIndenterAndTheLabsPlatenAreBothSamples) {
  const CompressSpec sim = read_compress_spec(
      Config::load(std::string(GANGUE_SOURCE_DIR) + "/samples/compress/n04.toml", {}));
  EXPECT_DOUBLE_EQ(sim.loading.platen_diameter, 0.060);
  EXPECT_TRUE(sim.analysis.compare_study);
  EXPECT_EQ(sim.analysis.stresses, (std::vector<double>{0.1e6, 1.1e6, 1.78e6, 3.7e6}));
  const CompressSpec lab = read_compress_spec(
      Config::load(std::string(GANGUE_SOURCE_DIR) + "/samples/compress/n04_lab.toml", {}));
  EXPECT_DOUBLE_EQ(lab.loading.platen_diameter, lab.drum.diameter);
  expect_refused("compression.platen_diameter=\"130 mm\"", "compression.platen_diameter", "130 mm");
  expect_refused("compression.seating_stress=\"5 MPa\"", "compression.seating_stress", "5 MPa");
  expect_refused("compression.level_stress=\"-1 kPa\"", "compression.level_stress", "-1 kPa");
  expect_refused("compression.level_stress=\"5 MPa\"", "compression.level_stress", "5 MPa");
  expect_refused("compression.level_stress=\"5 m/s\"", "compression.level_stress", "5 m/s");
  expect_refused("compression.level_speed=\"-0.1 m/s\"", "compression.level_speed", "-0.1 m/s");
}

}  // namespace
}  // namespace pipelines

namespace pipelines {
namespace {

/// The overrides stress_config applies: control = "stress" first, then `overrides`.
std::vector<std::string> stress_overrides(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), "compression.control=\"stress\"");
  return overrides;
}

/// n04.toml under stress control (its target_stress line left out) with `overrides`.
Config stress_config(const std::vector<std::string>& overrides) {
  std::string text = sample_text();
  const std::size_t at = text.find("target_stress = ");
  text.erase(at, text.find('\n', at) - at);
  return Config::parse(text, "n04.toml", stress_overrides(overrides));
}

void expect_stress_refused(const std::vector<std::string>& overrides, const std::string& key,
                           const std::string& value) {
  try {
    read_compress_spec(stress_config(overrides));
    FAIL() << overrides.back();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    // Blamed on the override that set the key, else on the file (docs/config.md).
    std::string origin = "n04.toml";
    for (const std::string& o : stress_overrides(overrides)) {
      const std::string set = o.substr(0, o.find('='));
      if (key == set || key.rfind(set + ".", 0) == 0) origin = "--set '" + o + "'";
    }
    EXPECT_NE(m.find(origin), std::string::npos) << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(value), std::string::npos) << m;
  }
}

TEST(CompressSpec, AStressProgramReadsWithUnitsAndDefaults) {
  const CompressSpec s = read_compress_spec(stress_config(
      {"compression.program=[{stress=\"1.1 MPa\", hold=\"20 ms\"}, {stress=\"3.7 MPa\", "
       "hold=\"0.05 s\", ramp_time=\"10 ms\"}]"}));
  EXPECT_EQ(s.loading.control, LoadControl::kStress);
  ASSERT_EQ(s.loading.program.size(), 2u);
  EXPECT_DOUBLE_EQ(s.loading.program[0].stress, 1.1e6);
  EXPECT_DOUBLE_EQ(s.loading.program[0].hold, 0.020);
  EXPECT_DOUBLE_EQ(s.loading.program[0].ramp_time, 0.0);
  EXPECT_DOUBLE_EQ(s.loading.program[1].ramp_time, 0.010);
  EXPECT_DOUBLE_EQ(s.loading.servo_max_speed, 0.0);  // 0 = compression.rate
  EXPECT_DOUBLE_EQ(s.loading.servo_relaxation, 1.0);
  // Displacement control stays the default, with no program.
  const CompressSpec d = read_compress_spec(Config::parse(sample_text(), "n04.toml"));
  EXPECT_EQ(d.loading.control, LoadControl::kDisplacement);
  EXPECT_TRUE(d.loading.program.empty());
}

TEST(CompressSpec, BadStressProgramKeysAreRefusedNamingThem) {
  const std::string ok = "{stress=\"1 MPa\", hold=\"10 ms\"}";
  expect_stress_refused({"compression.control=\"force\""}, "compression.control", "force");
  expect_stress_refused({}, "compression.program", "at least one");
  expect_stress_refused({"compression.program=[{stress=\"-1 MPa\", hold=\"10 ms\"}]"},
                        "compression.program.0.stress", "-1 MPa");
  expect_stress_refused({"compression.program=[{stress=\"1 MPa\", hold=\"10 mm\"}]"},
                        "compression.program.0.hold", "10 mm");
  expect_stress_refused({"compression.program=[{stress=\"1 MPa\", hold=0}]"},
                        "compression.program.0.hold", "must be > 0");
  expect_stress_refused({"compression.program=[{stress=\"1 MPa\"}]"}, "compression.program.0.hold",
                        "missing");
  expect_stress_refused({"compression.program=[" + ok + ", {stress=\"0.5 MPa\", hold=\"1 s\"}]"},
                        "compression.program.1.stress", "0.5 MPa");
  expect_stress_refused(
      {"compression.program=[{stress=\"1 MPa\", hold=\"10 ms\", ramp_time=\"-1 ms\"}]"},
      "compression.program.0.ramp_time", "-1 ms");
  expect_stress_refused({"compression.program=[{stress=\"1 MPa\", hold=\"10 ms\", hld=1}]"},
                        "compression.program.0.hld", "unknown");
  expect_stress_refused({"compression.program=[{stress=\"1 kPa\", hold=\"10 ms\"}]"},
                        "compression.program.0.stress", "seating_stress");
  expect_stress_refused({"compression.program=[" + ok + "]", "compression.servo_max_speed=-1"},
                        "compression.servo_max_speed", "-1");
  expect_stress_refused({"compression.program=[" + ok + "]", "compression.servo_relaxation=2"},
                        "compression.servo_relaxation", "2");
  expect_stress_refused({"compression.program=[" + ok + "]", "compression.target_stress=\"2 MPa\""},
                        "compression.target_stress", "not used");
  // Stress-control keys under displacement control are refused, not ignored.
  expect_refused("compression.program=[" + ok + "]", "compression.program", "control");
  expect_refused("compression.servo_relaxation=0.2", "compression.servo_relaxation", "control");
}

}  // namespace
}  // namespace pipelines

#include "pipelines/compress/compress_spec.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace pipelines {
namespace {

std::string sample_text() {
  std::ifstream in(std::string(GANGUE_SOURCE_DIR) + "/samples/compress/n04.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Expects read_compress_spec to refuse the sample with `override`, naming key and value.
void expect_refused(const std::string& override, const std::string& key, const std::string& value) {
  const Config cfg = Config::parse(sample_text(), "n04.toml", {override});
  try {
    read_compress_spec(cfg);
    FAIL() << override;
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("n04.toml"), std::string::npos) << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(value), std::string::npos) << m;
  }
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
  expect_refused("grading.sieves=[\"20 mm\",\"10 mm\",\"30 mm\",\"40 mm\"]", "grading.sieves",
                 "out of order");
  expect_refused("shapes.ratio=[3,-1,2.3,1.5,2]", "shapes.ratio", "-1");
  expect_refused("shapes.ratio=[0,0,0,0,0]", "shapes.ratio", "zero");
  expect_refused("drum.diameter=\"60 mm\"", "drum.diameter", "too small");
  expect_refused("compression.rate=\"0.1 kg\"", "compression.rate", "0.1 kg");
  expect_refused("compression.frcition=1", "compression.frcition", "unknown");
}

TEST(CompressSpec, LibraryShapeRatioIsReadAsObjectOrArray) {
  const auto dir = std::filesystem::temp_directory_path();
  {
    std::ofstream o(dir / "pipes_lib_obj.json");
    o << R"({"shape_ratio": {"ellipsoid": 3, "cone": 1.2, "sheet": 2.3, "prism": 1.5, "cylinder": 2}})";
  }
  {
    std::ofstream o(dir / "pipes_lib_arr.json");
    o << R"({"shape_ratio": [1, 2, 3, 4, 5]})";
  }
  EXPECT_DOUBLE_EQ(read_library_shape_ratio(dir / "pipes_lib_obj.json")[1], 1.2);
  EXPECT_DOUBLE_EQ(read_library_shape_ratio(dir / "pipes_lib_arr.json")[4], 5.0);
  std::filesystem::remove(dir / "pipes_lib_obj.json");
  std::filesystem::remove(dir / "pipes_lib_arr.json");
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
  EXPECT_EQ(read.factory.resolution.spheres_along, def.factory.resolution.spheres_along);
  EXPECT_EQ(read.analysis.height_bins, def.analysis.height_bins);
  EXPECT_EQ(read.checkpoint.wall_interval, def.checkpoint.wall_interval);
  EXPECT_EQ(read.deposition.fill_height, def.deposition.fill_height);
}

}  // namespace
}  // namespace pipelines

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

#include "core/json_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace core {
namespace {

TEST(JsonFile, ReadsAndNamesTheFileInEveryError) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto good = dir / "gangue_core_good.json", bad = dir / "gangue_core_bad.json";
  std::ofstream(good) << R"({"a": [1, 2.5]})";
  std::ofstream(bad) << R"({"a": )";
  EXPECT_DOUBLE_EQ(read_json_file(good, "a test file").at("a").at(1).get<double>(), 2.5);
  try {
    read_json_file(bad, "a test file");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gangue_core_bad.json: not valid JSON"),
              std::string::npos);
  }
  try {
    read_json_file(dir / "gangue_core_absent.json", "the shape library");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gangue_core_absent.json: cannot open the shape library"),
              std::string::npos);
  }
  EXPECT_THROW(parse_json("[1,", "x"), std::invalid_argument);
}

}  // namespace
}  // namespace core

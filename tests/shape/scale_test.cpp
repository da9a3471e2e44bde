#include "shape/scale.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace shape {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path dir =
      fs::temp_directory_path() /
      ("gangue_scale_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
  }
};

TEST(Scale, SidecarForms) {
  TempDir t;
  EXPECT_FALSE(read_scale_sidecar(t.dir / "a.jpg").has_value());  // none: unscaled
  t.write("a.scale", "mm_per_px = 0.39\n");
  EXPECT_DOUBLE_EQ(*read_scale_sidecar(t.dir / "a.jpg"), 0.39);
  t.write("a.jpg.scale", "0.884");  // <photo>.scale wins over <stem>.scale
  EXPECT_DOUBLE_EQ(*read_scale_sidecar(t.dir / "a.jpg"), 0.884);
  t.write("b.scale", "  mm_per_px=2.5e-1  \n");
  EXPECT_DOUBLE_EQ(*read_scale_sidecar(t.dir / "b.png"), 0.25);
}

TEST(Scale, BadSidecarNamesTheFile) {
  TempDir t;
  for (const std::string text : {"mm_per_px = -1", "mm_per_px = 0", "px_per_mm = 3", "0.39 mm",
                                 "scale: 0.39", "", "mm_per_px = nan"}) {
    t.write("c.scale", text);
    try {
      read_scale_sidecar(t.dir / "c.tif");
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("c.scale"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace shape

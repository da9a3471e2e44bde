// gangue repose as a user runs it: a small heap of the CI sample, every output file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

TEST(ReposeCli, ASmallHeapWritesSummaryProfilePlotAndVtk) {
  std::string templ = (fs::temp_directory_path() / "gangue_repose_cli_XXXXXX").string();
  ASSERT_NE(::mkdtemp(templ.data()), nullptr);
  const fs::path out = fs::path(templ) / "out";
  // 0.05 kg (59 particles) lifted at 0.3 m/s: ~3 s on one core.
  const std::string cmd = std::string("OMP_NUM_THREADS=1 '") + GANGUE_BIN + "' repose '" +
                          GANGUE_SOURCE_DIR + "/samples/repose/ci.toml' --out '" + out.string() +
                          "' -q --set 'sample.mass=\"0.05 kg\"' --set " +
                          "'cylinder.lift_speed=\"0.3 m/s\"' > '" + templ + "/log' 2>&1";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << cmd;
  for (const char* f : {"summary.json", "profile.csv", "heap_profile.png", "heap_profile.svg",
                        "particles.vtp", "config.resolved.toml"})
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  const nlohmann::json& a = j.at("angle_deg");
  ASSERT_EQ(a.at("per_sector").size(), 8u);
  ASSERT_EQ(a.at("sections").size(), 4u);
  int fitted = 0;
  for (const nlohmann::json& s : a.at("per_sector")) fitted += s.at("angle_deg").is_number();
  EXPECT_EQ(fitted, a.at("sectors_fitted").get<int>());
  EXPECT_GT(fitted, 0);
  EXPECT_GT(j.at("heap").at("height_m").get<double>(), 0.0);
  EXPECT_GT(j.at("sample").at("particles").get<int>(), 20);
  EXPECT_GT(j.at("times").at("rest_end_s").get<double>(),
            j.at("times").at("lift_end_s").get<double>());
  std::ifstream csv(out / "profile.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "sector,azimuth_lo_deg,azimuth_hi_deg,r_m,z_top_m,height_above_base_m,on_flank");
  std::error_code ec;
  fs::remove_all(templ, ec);
}

}  // namespace

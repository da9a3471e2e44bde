// The template set `gangue run` makes (gangue shape on the shipped photographs, then gangue
// clump --library at the study's density) inserted into a small drum by real LIGGGHTS
// (Debian's liggghts, LIGGGHTS-PUBLIC 3.8) with samples/liggghts/drum.in. Skipped where
// liggghts is not installed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/pipelines/subprocess_util.hpp"

namespace {

namespace fs = std::filesystem;
using test_subprocess::slurp;
using test_subprocess::spawn;
using test_subprocess::wait_for;
const fs::path kSamples = fs::path(GANGUE_SOURCE_DIR) / "samples";

/// The liggghts executable on PATH, or empty.
fs::path find_liggghts() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / "liggghts").c_str(), X_OK) == 0)
      return fs::path(d) / "liggghts";
  return {};
}

TEST(LiggghtsExport, RunTemplateSetFillsADrumInLiggghtsSlow) {
  const fs::path liggghts = find_liggghts();
  if (liggghts.empty()) GTEST_SKIP() << "liggghts is not installed (apt-get install liggghts)";
  const fs::path dir =
      fs::temp_directory_path() / ("gangue_liggghts_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = dir / "log.txt";
  ASSERT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (kSamples / "photos").string(), "--out",
                            (dir / "shape").string(), "--quiet"},
                           log)),
            0)
      << slurp(log);
  const fs::path clump = dir / "clump";
  ASSERT_EQ(wait_for(spawn({GANGUE_BIN, "clump", "--library", (dir / "shape/library.json").string(),
                            "--spheres", "12", "--density", "2700", "--no-metrics", "--out",
                            clump.string(), "--quiet"},
                           log)),
            0)
      << slurp(log);
  ASSERT_TRUE(fs::exists(clump / "liggghts_templates.in")) << slurp(log);

  // What LIGGGHTS should insert: pdd_gangue's mass fractions w_k = n_k m_k / sum n m turn back
  // into number shares n_k, so N particles weigh N sum(n m) / sum(n) (exact for insert/pack's
  // default 'random_distribute exact' when N n_k / sum n is whole, as for these 8 : 1 : 1).
  const std::string set = slurp(clump / "liggghts_templates.in");
  const std::regex member(R"(# (\S+): number share (\S+), mass (\S+) kg)");
  double sum_n = 0, sum_nm = 0;
  int n_templates = 0, n_spheres = 12;
  for (std::sregex_iterator it(set.begin(), set.end(), member), end; it != end; ++it) {
    const double n = std::stod((*it)[2]), m = std::stod((*it)[3]);
    sum_n += n;
    sum_nm += n * m;
    ++n_templates;
    const auto t = nlohmann::json::parse(slurp(clump / ((*it)[1].str() + ".json")));
    EXPECT_EQ(t["mass_properties"]["density"].get<double>(), 2700.0);
    EXPECT_NEAR(t["mass_properties"]["mass"].get<double>(), m, 1e-15 * m);
    EXPECT_EQ(t["spheres"].size(), 12u);
  }
  ASSERT_GE(n_templates, 2) << set;  // a set, with several types and seeds
  const int n_particles = 60;
  const fs::path lig_log = dir / "liggghts.txt";
  const std::string cmd = "cd '" + clump.string() + "' && '" + liggghts.string() + "' -in '" +
                          (kSamples / "liggghts" / "drum.in").string() +
                          "' -var nsteps 300 -var n " + std::to_string(n_particles) + " -log none";
  ASSERT_EQ(wait_for(spawn({"/bin/sh", "-c", cmd}, lig_log)), 0) << slurp(lig_log);
  const std::string out = slurp(lig_log);
  EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(out, m, std::regex(R"(inserted (\d+) particle templates \(mass (\S+)\))")))
      << out;
  EXPECT_EQ(std::stoi(m[1]), n_particles);
  EXPECT_NEAR(std::stod(m[2]) / (n_particles * sum_nm / sum_n), 1.0, 1e-5) << out;
  // 300 steps ran with every sphere of every clump.
  EXPECT_TRUE(std::regex_search(
      out, std::regex(R"(\n\s+300\s+)" + std::to_string(n_particles * n_spheres) + R"(\s)")))
      << out;
  fs::remove_all(dir);
}

}  // namespace

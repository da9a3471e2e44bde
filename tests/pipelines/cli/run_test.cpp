// `gangue run` end to end on a tiny project (two shipped photographs, 4-sphere templates, a
// 46-particle compression): the report is written, an unchanged re-run skips every stage,
// and a run interrupted in its compress stage resumes from the checkpoint to the same curve.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/pipelines/subprocess_util.hpp"

namespace {

namespace fs = std::filesystem;
using test_subprocess::slurp;
using test_subprocess::spawn;
using test_subprocess::wait_for;
const fs::path kSamples = fs::path(GANGUE_SOURCE_DIR) / "samples";

struct TinyProject {
  fs::path dir, project;
  TinyProject() {
    dir = fs::temp_directory_path() / ("gangue_run_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "photos");
    for (const char* f : {"zh_square.png", "zh_rect_r0.png", "zh_reg_pen.png"})
      fs::copy_file(kSamples / "photos" / f, dir / "photos" / f);
    project = dir / "project.toml";
    std::ofstream(project) << "[shape]\nphotos = [\"photos\"]\n[clump]\nspheres = 4\n"
                           << "[compress]\nconfig = \""
                           << (kSamples / "compress" / "ci.toml").string() << "\"\n";
  }
  ~TinyProject() { fs::remove_all(dir); }
  std::vector<std::string> args(const fs::path& out) const {
    std::vector<std::string> a = {GANGUE_BIN,  "run", project.string(), "--out", out.string(),
                                  "--threads", "1",   "--set"};
    for (const char* s :
         {"compress.sample.mass=\"0.1 kg\"", "compress.drum.diameter=\"30 mm\"",
          "compress.grading.d_max=\"10 mm\"",
          "compress.grading.sieves=[\"5 mm\",\"7.5 mm\",\"10 mm\"]",
          "compress.grading.cutoff=\"5 mm\"", "compress.compression.target_stress=\"0.3 MPa\"",
          "compress.analysis.stresses=[]", "compress.output.vtk=false",
          "compress.deposition.settle_speed=\"0.02 m/s\"", "compress.compression.rate=\"0.3 m/s\"",
          "compress.checkpoint.step_interval=4000"})
      a.push_back(s);
    return a;
  }
};

TEST(GangueRun, TinyProjectReportSkipAndResumeSlow) {
  const TinyProject p;
  const fs::path log = p.dir / "log.txt";
  const fs::path straight = p.dir / "straight";
  ASSERT_EQ(wait_for(spawn(p.args(straight), log)), 0) << slurp(log);
  for (const char* f : {"report.md", "manifest.json", "shape/library.json",
                        "compress/stress_strain.csv", "compress/summary.json"})
    EXPECT_TRUE(fs::exists(straight / f)) << f;
  const std::string report = slurp(straight / "report.md");
  EXPECT_NE(report.find("Confined compression"), std::string::npos);
  EXPECT_NE(report.find("stress_strain.png"), std::string::npos) << "the curve plot is linked";
  // Readable tables, not JSON dumps: shape statistics, templates, moduli, force chains.
  for (const char* t : {"| size class | shape | count |", "| template |", "E_s MPa |",
                        "| state | strain | stress MPa | chains | strong | weak |",
                        "**Bed after deposition**", "porosity"})
    EXPECT_NE(report.find(t), std::string::npos) << t << "\n" << report;
  EXPECT_EQ(report.find("```json"), std::string::npos);
  // The templates carry the compress config's gangue density (ci.toml: 2700 kg/m^3), and the
  // LIGGGHTS set is written beside them.
  EXPECT_TRUE(fs::exists(straight / "clump" / "liggghts_templates.in"));
  int n_templates = 0;
  for (const auto& e : fs::directory_iterator(straight / "clump")) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() != ".json" || f == "summary.json" || f == "templates.json") continue;
    const auto t = nlohmann::json::parse(slurp(e.path()));
    EXPECT_EQ(t["mass_properties"]["density"].get<double>(), 2700.0) << f;
    ++n_templates;
  }
  EXPECT_GE(n_templates, 1);
  // The compress stage draws from the clump stage's templates.json with the library's totals
  // as shape ratio (the photos carry no scale: one "unscaled" sieve class for every size),
  // each class's share being its count over all particles, not its most populous cell's.
  const auto lib = nlohmann::json::parse(slurp(straight / "shape" / "library.json"));
  const auto summary = nlohmann::json::parse(slurp(straight / "compress" / "summary.json"));
  // Every warning of the run is in the report, too (this tiny bed has one: its platen is
  // seated on protruding grains).
  EXPECT_FALSE(summary.at("dem").at("warnings").empty());
  for (const std::string w : summary.at("dem").at("warnings"))
    EXPECT_NE(report.find("- " + w), std::string::npos) << w;
  const auto tlib = nlohmann::json::parse(slurp(straight / "clump" / "templates.json"));
  EXPECT_EQ(tlib.at("shape_ratio"), lib.at("shape_ratio"));
  ASSERT_EQ(tlib.at("cells").size(), lib.at("classes").size());  // a template per cell
  for (std::size_t i = 0; i < tlib.at("cells").size(); ++i) {
    EXPECT_EQ(tlib["cells"][i]["count"], lib["classes"][i]["count"]);
    EXPECT_EQ(tlib["cells"][i]["templates"][0]["source"]["kind"], "parametric");
  }
  const std::vector<std::string> order = lib.at("shape_ratio_order");
  ASSERT_FALSE(summary.at("sample").at("cells").empty());
  for (const auto& c : summary.at("sample").at("cells")) {
    const std::string shape = c.at("shape");
    const auto k = std::find(order.begin(), order.end(), shape) - order.begin();
    EXPECT_NEAR(c.at("target_ratio").get<double>(), lib.at("shape_ratio").at(k).get<double>(),
                1e-12)
        << shape;
    EXPECT_EQ(c.at("source"), "measured");
    for (const auto& t : c.at("templates"))
      EXPECT_EQ(t.at("name"), "unscaled_" + shape);  // the clump stage's template of the cell
  }
  EXPECT_NE(report.find("| sieve mm | shape | target share |"), std::string::npos) << report;
  const auto manifest = nlohmann::json::parse(slurp(straight / "manifest.json"));
  for (const char* s : {"shape", "clump", "compress"}) EXPECT_TRUE(manifest["stages"].contains(s));
  EXPECT_FALSE(manifest.contains("started") && !manifest["started"].empty());

  // Unchanged inputs: every stage is skipped.
  std::ofstream(log, std::ios::trunc).close();
  ASSERT_EQ(wait_for(spawn(p.args(straight), log)), 0) << slurp(log);
  const std::string again = slurp(log);
  for (const char* s :
       {"[shape] inputs unchanged", "[clump] inputs unchanged", "[compress] inputs unchanged"})
    EXPECT_NE(again.find(s), std::string::npos) << again;

  // Interrupted in the compress stage (after its first checkpoint), then re-run: it resumes.
  const fs::path cut = p.dir / "cut";
  std::ofstream(log, std::ios::trunc).close();
  const pid_t pid = spawn(p.args(cut), log);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(cut / "compress" / "checkpoint.bin") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGINT);
  const int rc = wait_for(pid);
  if (rc == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_EQ(rc, 130) << slurp(log);
  EXPECT_NE(slurp(log).find("run the same gangue run again to resume"), std::string::npos)
      << slurp(log);
  EXPECT_FALSE(fs::exists(cut / "report.md"));
  std::ofstream(log, std::ios::trunc).close();
  ASSERT_EQ(wait_for(spawn(p.args(cut), log)), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("resuming the interrupted run"), std::string::npos) << slurp(log);
  EXPECT_EQ(slurp(cut / "compress" / "stress_strain.csv"),
            slurp(straight / "compress" / "stress_strain.csv"));
  EXPECT_TRUE(fs::exists(cut / "report.md"));
}

}  // namespace

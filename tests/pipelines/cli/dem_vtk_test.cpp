// gangue dem writes the VTK series of gangue compress (issue 17 item 4): a tiny scenario run
// by the executable, its .pvd listing one frame per vtk_interval, each .vtp declaring one point
// per sphere; VTK's reader and scripts/render.py load it where python3-vtk9 is installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/pipelines/subprocess_util.hpp"
#include "tests/pipelines/test_util.hpp"

namespace {

namespace fs = std::filesystem;
using test_subprocess::slurp;

// Six spheres falling onto a floor: 4 ms simulated, CSV rows every 2 ms, VTK every 1 ms.
const std::string kScenario = R"(
[simulation]
duration = "4 ms"
output_interval = "2 ms"

[output]
vtk_interval = "1 ms"
)" + test_util::kGangueOnAFloor +
                              R"(
[[fill]]
count = 6
radius_min = "2 mm"
radius_max = "3 mm"
material = "gangue"
center = [0.0, 0.0, 0.0]
region_radius = "10 mm"
z_min = "0 mm"
z_max = "12 mm"
)";

struct DemRun {
  fs::path dir, out;
  int code = -1;
  std::string log;
};

DemRun run_dem(const std::string& name, const std::string& extra_toml,
               const std::vector<std::string>& extra_args = {}) {
  DemRun r;
  r.dir = test_util::make_temp_dir("gangue_dem_vtk_" + name + "_");
  const fs::path scenario = test_util::write_file(r.dir, "s.toml", kScenario + extra_toml);
  r.out = r.dir / "out";
  std::vector<std::string> a = {"dem", scenario.string(), "--out", r.out.string(), "-q"};
  a.insert(a.end(), extra_args.begin(), extra_args.end());
  const test_util::GangueRun run = test_util::run_gangue(a, r.dir / "log.txt");
  r.code = run.code;
  r.log = run.output;
  return r;
}

/// (time, file) of each DataSet of a .pvd.
std::vector<std::pair<double, std::string>> datasets(const fs::path& pvd) {
  const std::string s = slurp(pvd);
  const std::regex re("<DataSet timestep=\"([^\"]+)\" part=\"0\" file=\"([^\"]+)\"");
  std::vector<std::pair<double, std::string>> v;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re); it != std::sregex_iterator(); ++it)
    v.emplace_back(std::stod((*it)[1]), (*it)[2]);
  return v;
}

long declared(const std::string& vtp, const char* what) {
  const std::smatch m = [&] {
    std::smatch mm;
    std::regex_search(vtp, mm, std::regex(std::string(what) + "=\"([0-9]+)\""));
    return mm;
  }();
  return m.empty() ? -1 : std::stol(m[1]);
}

TEST(DemVtk, SeriesListsAFramePerIntervalWithOnePointPerSphere) {
  const DemRun r = run_dem("series", "");
  ASSERT_EQ(r.code, 0) << r.log;
  const auto frames = datasets(r.out / "particles.pvd");
  // t = 0, 1, 2, 3, 4 ms as whole steps (1 ms rounds to a step count), and the end of the run
  // if it falls between two of them.
  ASSERT_GE(frames.size(), 5u) << slurp(r.out / "particles.pvd");
  ASSERT_LE(frames.size(), 6u) << slurp(r.out / "particles.pvd");
  EXPECT_EQ(frames.front().first, 0.0);
  EXPECT_NEAR(frames.back().first, 4e-3, 2e-5);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f > 0 && f < 5) {
      EXPECT_NEAR(frames[f].first, 1e-3 * f, 2e-5) << f;
    }
    const std::string vtp = slurp(r.out / frames[f].second);
    ASSERT_FALSE(vtp.empty()) << frames[f].second;
    EXPECT_EQ(declared(vtp, "NumberOfPoints"), 6) << frames[f].second;
    EXPECT_EQ(declared(vtp, "NumberOfVerts"), 6) << frames[f].second;
    for (const char* a : {"\"radius\"", "\"body_id\"", "\"velocity\"", "\"resultant_force\""})
      EXPECT_NE(vtp.find(std::string("Name=") + a), std::string::npos) << a;
  }
  const auto contacts = datasets(r.out / "contacts.pvd");
  ASSERT_EQ(contacts.size(), frames.size());
  for (const auto& c : contacts) {
    const std::string vtp = slurp(r.out / c.second);
    EXPECT_EQ(declared(vtp, "NumberOfPoints"), 2 * declared(vtp, "NumberOfLines")) << c.second;
  }
  const std::string summary = slurp(r.out / "summary.json");
  EXPECT_NE(summary.find("\"vtk_frames\": " + std::to_string(frames.size())), std::string::npos)
      << summary;

  // VTK's own reader and the render script, where python3-vtk9 is installed.
  std::string py;
  for (const char* p : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(p) + " -c 'import vtk' > /dev/null 2>&1").c_str()) == 0) {
      py = p;
      break;
    }
  if (py.empty()) GTEST_SKIP() << "python3 with vtk (python3-vtk9) missing";
  {
    std::ofstream s(r.dir / "check.py");
    s << "import sys, vtk, os\n"
         "import xml.etree.ElementTree as ET\n"
         "d = sys.argv[1]\n"
         "for kind in ('particles', 'contacts'):\n"
         "    for ds in ET.parse(os.path.join(d, kind + '.pvd')).getroot().iter('DataSet'):\n"
         "        r = vtk.vtkXMLPolyDataReader(); r.SetFileName(os.path.join(d, ds.get('file')))\n"
         "        r.Update(); assert r.GetErrorCode() == 0, ds.get('file')\n"
         "        if kind == 'particles':\n"
         "            p = r.GetOutput(); assert p.GetNumberOfPoints() == 6\n"
         "            assert p.GetPointData().GetArray('radius').GetRange()[0] >= 0.002 - 1e-12\n";
  }
  EXPECT_EQ(std::system((py + " " + (r.dir / "check.py").string() + " " + r.out.string()).c_str()),
            0);
  const bool display = std::getenv("DISPLAY") && *std::getenv("DISPLAY");
  if (!display && std::system("command -v xvfb-run > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no display and no xvfb-run (package xvfb)";
  const std::string cmd = std::string(display ? "" : "xvfb-run -a ") + py + " " +
                          (fs::path(GANGUE_SOURCE_DIR) / "scripts" / "render.py").string() + " " +
                          (r.out / "particles.pvd").string() + " --size 160x120 --out " +
                          (r.dir / "png").string() + " > " + (r.dir / "render.txt").string() +
                          " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(r.dir / "render.txt");
  EXPECT_NE(slurp(r.dir / "render.txt").find("6 points"), std::string::npos)
      << slurp(r.dir / "render.txt");
  char last[32];
  std::snprintf(last, sizeof last, "particles_%03zu.png", frames.size() - 1);
  EXPECT_GT(fs::file_size(r.dir / "png" / last), 0u);
  fs::remove_all(r.dir);
}

TEST(DemVtk, OffWritesNoSeriesAndAZeroIntervalIsBadInput) {
  DemRun r = run_dem("off", "", {"--set", "output.vtk=false"});
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_TRUE(fs::exists(r.out / "bodies.csv"));
  EXPECT_FALSE(fs::exists(r.out / "particles.pvd"));
  EXPECT_FALSE(fs::exists(r.out / "vtk"));
  fs::remove_all(r.dir);
  r = run_dem("zero", "", {"--set", "output.vtk_interval=0"});
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_NE(r.log.find("output.vtk_interval"), std::string::npos) << r.log;
  EXPECT_FALSE(fs::exists(r.out));
  fs::remove_all(r.dir);
}

}  // namespace

#include "pipelines/compress/vtk_output.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/pipelines/compress/synthetic_run.hpp"

namespace pipelines {
namespace {

TEST(VtkOutput, ParticlesContactsAndWallsDeclareTheirCounts) {
  const CompressionRun run = testing::synthetic_run();
  std::ostringstream p, c, w;
  write_particles_vtp(p, run, run.snapshots[0]);
  write_contacts_vtp(c, run.snapshots[0], 1.0 / 3.0);
  write_walls_vtp(w, run, run.snapshots[0]);
  EXPECT_NE(p.str().find("NumberOfPoints=\"3\" NumberOfVerts=\"3\""), std::string::npos);
  EXPECT_NE(p.str().find("Name=\"angular_velocity\" NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_NE(c.str().find("NumberOfPoints=\"4\" NumberOfVerts=\"0\" NumberOfLines=\"2\""),
            std::string::npos);
  EXPECT_NE(w.str().find("NumberOfPolys=\"50\""), std::string::npos);
}

// VTK's own reader (Debian python3-vtk9) loads the series written by write_vtk_series.
TEST(VtkOutput, VtkReaderLoadsTheSeries) {
  const CompressionRun run = testing::synthetic_run();
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "pipes_vtk_test";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const auto files =
      write_vtk_series(run, {0, 1, 1}, {"initial", "A", "final"}, 1.0 / 3.0, true, out);
  ASSERT_EQ(files.size(), 3u);
  const std::string py = testing::python_with_vtk();
  if (py.empty()) GTEST_SKIP() << "python3 with vtk (python3-vtk9) missing";
  {
    std::ofstream py(out / "check.py");
    py << "import sys, vtk\n"
          "d = sys.argv[1]\n"
          "def load(f):\n"
          "    r = vtk.vtkXMLPolyDataReader(); r.SetFileName(d + '/' + f); r.Update()\n"
          "    assert r.GetErrorCode() == 0, f\n"
          "    return r.GetOutput()\n"
          "p = load('vtk/particles_001.vtp'); c = load('vtk/contacts_001.vtp'); w = "
          "load('vtk/walls_000.vtp')\n"
          "assert p.GetNumberOfPoints() == 3, p.GetNumberOfPoints()\n"
          "assert p.GetPointData().GetArray('body_id').GetValue(2) == 1\n"
          "assert c.GetNumberOfCells() == 2 and "
          "abs(c.GetCellData().GetArray('force_N').GetValue(0) - 11) < 1e-9\n"
          "assert w.GetNumberOfCells() == 50\n"
          "import xml.etree.ElementTree as ET\n"
          "sets = ET.parse(d + '/particles.pvd').getroot().findall('.//DataSet')\n"
          "assert len(sets) == 2, len(sets)\n";
  }
  const std::string cmd = py + " " + (out / "check.py").string() + " " + out.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  std::filesystem::remove_all(out);
}

// The loading animation: its own particles and walls series, one frame per stored frame, in
// animation_*.pvd beside (not instead of) the analysis states.
TEST(VtkOutput, AnimationIsItsOwnSeries) {
  CompressionRun run = testing::synthetic_run();
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "pipes_vtk_anim";
  std::filesystem::remove_all(out);
  EXPECT_TRUE(write_vtk_animation(run, out).empty());  // no frames: nothing written
  EXPECT_FALSE(std::filesystem::exists(out));
  for (int k = 0; k < 3; ++k) {
    StateSnapshot f = run.snapshots[k % 2];
    f.contacts.clear();
    f.time = 0.5 * k;
    f.label = "frame " + std::to_string(k);
    run.animation.push_back(f);
  }
  const auto files = write_vtk_animation(run, out);
  ASSERT_EQ(files, (std::vector<std::string>{"animation_particles.pvd", "animation_walls.pvd"}));
  std::ostringstream pvd;
  pvd << std::ifstream(out / "animation_particles.pvd").rdbuf();
  EXPECT_NE(pvd.str().find("timestep=\"1\" part=\"0\" file=\"vtk/animation_particles_002.vtp\" "
                           "name=\"frame 2\""),
            std::string::npos)
      << pvd.str();
  std::ostringstream p;
  p << std::ifstream(out / "vtk" / "animation_particles_002.vtp").rdbuf();
  EXPECT_NE(p.str().find("NumberOfPoints=\"3\" NumberOfVerts=\"3\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "vtk" / "animation_walls_002.vtp"));
  EXPECT_FALSE(std::filesystem::exists(out / "particles.pvd"));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace pipelines

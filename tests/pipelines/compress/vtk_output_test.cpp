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

}  // namespace
}  // namespace pipelines

#include "clump/mesh_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "clump/mass_properties.hpp"
#include "test_util.hpp"

namespace clump {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name, const std::string& content) {
  const fs::path p = fs::temp_directory_path() / ("gangue_clump_" + name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

TEST(MeshIo, UnreadableAndMissingFilesAreRefusedByName) {
  const fs::path junk = temp_file("junk.stl", "this is not a mesh");
  try {
    load_mesh(junk);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("gangue_clump_junk.stl"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_mesh("/nonexistent/rock.ply"), std::runtime_error);
  const fs::path bad_ply = temp_file("bad.ply", "ply\nformat ascii 1.0\nelement vertex 2\n");
  EXPECT_THROW(load_mesh(bad_ply), std::exception);
}

TEST(MeshIo, AssimpStlRoundTripKeepsTheSolid) {
  const TriMesh box = testing::box(1, 2, 3);
  const fs::path p = temp_file("box.stl", encode_mesh(box, "stl"));
  const TriMesh back = load_mesh(p);  // STL goes through assimp, vertices welded
  EXPECT_EQ(back.V.rows(), 8);
  EXPECT_NEAR(mesh_mass_properties(back).volume, 6.0, 1e-6);
  const fs::path o = temp_file("box.obj", encode_mesh(box, "obj"));
  EXPECT_NEAR(mesh_mass_properties(load_mesh(o)).volume, 6.0, 1e-6);
  EXPECT_NEAR(mesh_mass_properties(read_mesh_assimp(o)).volume, 6.0, 1e-6);
}

TEST(MeshIo, OpenMeshFileIsRefusedNamingTheFile) {
  TriMesh open = testing::box(1, 1, 1);
  open.F.conservativeResize(10, 3);
  const fs::path p = temp_file("open_box.stl", encode_mesh(open, "stl"));
  try {
    load_mesh(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("open_box.stl"), std::string::npos) << e.what();
  }
}

// Our PLY (ASCII, binary little- and big-endian) and OFF readers give the same solid as the
// exporter's own round trip, from a file or from memory.
TEST(MeshIo, PlyAndOffReadersKeepTheSolid) {
  const TriMesh box = testing::box(1, 2, 3);
  auto header = [&](const std::string& format) {
    return "ply\nformat " + format + " 1.0\ncomment a box\nelement vertex " +
           std::to_string(box.V.rows()) +
           "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
           "element face " +
           std::to_string(box.F.rows()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  };
  auto raw = [](auto value, bool big) {
    std::string b(reinterpret_cast<const char*>(&value), sizeof value);
    if (big) std::reverse(b.begin(), b.end());
    return b;
  };
  std::ostringstream ascii;
  ascii << header("ascii");
  std::string le = header("binary_little_endian"), be = header("binary_big_endian");
  for (Eigen::Index i = 0; i < box.V.rows(); ++i) {
    ascii << box.V(i, 0) << ' ' << box.V(i, 1) << ' ' << box.V(i, 2) << " 7\n";
    for (int c = 0; c < 3; ++c) le += raw(box.V(i, c), false), be += raw(box.V(i, c), true);
    le += char(7), be += char(7);
  }
  std::ostringstream off;
  off << "OFF\n# a box\n" << box.V.rows() << ' ' << box.F.rows() << " 0\n";
  for (Eigen::Index i = 0; i < box.V.rows(); ++i)
    off << box.V(i, 0) << ' ' << box.V(i, 1) << ' ' << box.V(i, 2) << "\n";
  for (Eigen::Index t = 0; t < box.F.rows(); ++t) {
    ascii << "3 " << box.F(t, 0) << ' ' << box.F(t, 1) << ' ' << box.F(t, 2) << "\n";
    off << "3 " << box.F(t, 0) << ' ' << box.F(t, 1) << ' ' << box.F(t, 2) << "\n";
    le += char(3), be += char(3);
    for (int c = 0; c < 3; ++c) le += raw(box.F(t, c), false), be += raw(box.F(t, c), true);
  }
  for (const auto& [name, bytes] : {std::pair<std::string, std::string>{"a.ply", ascii.str()},
                                    {"le.ply", le},
                                    {"be.ply", be},
                                    {"box.off", off.str()}}) {
    const TriMesh m = load_mesh(temp_file(name, bytes));
    EXPECT_EQ(m.V.rows(), 8) << name;
    EXPECT_NEAR(mesh_mass_properties(m).volume, 6.0, 1e-12) << name;
    const TriMesh mem = read_mesh_from_memory(bytes, fs::path(name).extension().string(), name);
    EXPECT_EQ(mem.F, read_mesh(temp_file(name, bytes)).F) << name;
  }
}

// Every shared real mesh reads as a closed solid whose exact volume and centroid match the
// independent figures of properties.jsonl.
TEST(MeshIo, SharedMeshesMatchTheirMeasuredProperties) {
  const fs::path dir = testing::shared_meshes();
  if (!fs::exists(dir / "properties.jsonl")) GTEST_SKIP() << "no " << dir;
  std::ifstream in(dir / "properties.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line);
    const TriMesh m = load_mesh(dir / j["file"].get<std::string>());
    EXPECT_EQ(m.F.rows(), j["faces"].get<int>()) << j["file"];
    const MassProperties mp = mesh_mass_properties(m);
    EXPECT_NEAR(mp.volume / j["volume"].get<double>(), 1.0, 1e-6) << j["file"];
    const double d = j["d_eq"].get<double>();
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(mp.center_of_mass[a], j["centroid"][a].get<double>(), 1e-6 * d);
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(mp.principal_moments[a] / j["principal_inertia_unit_density"][a].get<double>(),
                  1.0, 1e-5);
    ++n;
  }
  EXPECT_GE(n, 9);
}

}  // namespace
}  // namespace clump

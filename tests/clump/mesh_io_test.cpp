#include "clump/mesh_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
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

std::string raw_bytes(const void* value, std::size_t size, bool big) {
  std::string b(static_cast<const char*>(value), size);
  if (big) std::reverse(b.begin(), b.end());
  return b;
}

/// A PLY of `mesh` with a comment, an obj_info line and extra vertex properties (normals, a
/// colour), lines ended by `eol`; format "ascii", "binary_little_endian" or "binary_big_endian".
std::string ply_file(const TriMesh& mesh, const std::string& format, const std::string& eol) {
  std::string out = "ply" + eol + "format " + format + " 1.0" + eol + "comment made by a test" +
                    eol + "obj_info scanned stone" + eol + "element vertex " +
                    std::to_string(mesh.V.rows()) + eol + "property double x" + eol +
                    "property double y" + eol + "property double z" + eol + "property float nx" +
                    eol + "property float ny" + eol + "property float nz" + eol +
                    "property uchar red" + eol + "element face " + std::to_string(mesh.F.rows()) +
                    eol + "property list uchar int vertex_indices" + eol + "end_header" + eol;
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  std::ostringstream text;
  text.precision(17);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    if (ascii) {
      text << mesh.V(i, 0) << ' ' << mesh.V(i, 1) << ' ' << mesh.V(i, 2) << " 0 0 1 7" << eol;
      continue;
    }
    for (int c = 0; c < 3; ++c) out += raw_bytes(&mesh.V(i, c), 8, big);
    const float normal[3] = {0, 0, 1};
    for (float n : normal) out += raw_bytes(&n, 4, big);
    out += char(7);
  }
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    if (ascii) {
      text << "3 " << mesh.F(t, 0) << ' ' << mesh.F(t, 1) << ' ' << mesh.F(t, 2) << eol;
      continue;
    }
    out += char(3);
    for (int c = 0; c < 3; ++c) out += raw_bytes(&mesh.F(t, c), 4, big);
  }
  return out + text.str();
}

// assimp reads PLY in each byte order with LF, CRLF and CR-only headers (Rhino 7 writes CR
// only), skipping comments, obj_info and properties other than x, y, z; from a file or memory.
TEST(MeshIo, PlyInEveryByteOrderAndLineEndKeepsTheSolid) {
  TriMesh box = testing::box(1, 2, 3);
  // A first data byte of 0x0A (LF) after a CR-only end_header must stay data: x of vertex 0
  // is the double whose lowest byte is 10, 4.9e-323.
  const std::uint64_t bits = 10;
  std::memcpy(&box.V(0, 0), &bits, sizeof bits);
  for (const std::string eol : {"\n", "\r\n", "\r"})
    for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
      const std::string what = format + (eol == "\n" ? " LF" : eol == "\r" ? " CR" : " CRLF");
      const std::string bytes = ply_file(box, format, eol);
      SCOPED_TRACE(what);
      const TriMesh m = load_mesh(temp_file("eol.ply", bytes));
      EXPECT_EQ(m.V.rows(), 8) << what;
      EXPECT_EQ(m.F.rows(), 12) << what;
      EXPECT_NEAR(mesh_mass_properties(m).volume, 6.0, 1e-12) << what;
      const TriMesh mem = read_mesh_from_memory(bytes, ".PLY", "eol.ply");
      EXPECT_EQ(mem.F, read_mesh(temp_file("eol.ply", bytes)).F) << what;
    }
}

// OFF with comments and quads (split into fans), a 3MF (tests/data) and the formats assimp
// writes and reads (STL, OBJ, PLY, binary glTF 2) give the cube back. A cube of side 3 shifted by
// (10, 20, 30) has coordinates a float32 holds exactly, so the volume is exact.
TEST(MeshIo, OffObjStlGltfAnd3mfKeepTheSolid) {
  const std::string off =
      "OFF\r\n# a cube, quads\r\n8 6 12\r\n0 0 0\r\n3 0 0\r\n3 3 0\r\n0 3 0\r\n0 0 3\r\n"
      "3 0 3\r\n3 3 3\r\n0 3 3\r\n4 0 3 2 1\r\n4 4 5 6 7\r\n4 0 1 5 4\r\n4 1 2 6 5\r\n"
      "4 2 3 7 6\r\n4 3 0 4 7\r\n";
  const TriMesh cube = load_mesh(temp_file("cube.off", off));
  EXPECT_EQ(cube.F.rows(), 12);
  EXPECT_NEAR(mesh_mass_properties(cube).volume, 27.0, 1e-12);
  TriMesh shifted = testing::box(3, 3, 3);
  shifted.V.rowwise() += Eigen::RowVector3d(10, 20, 30);
  for (const std::string format : {"stl", "stla", "obj", "ply", "glb", "3mf"}) {
    const std::string ext = format == "stla" ? "stl" : format;
    const fs::path p =
        format == "3mf" ? fs::path(GANGUE_SOURCE_DIR) / "tests/data/meshes/cube_3mm_at_10_20_30.3mf"
                        : temp_file("shifted." + ext, encode_mesh(shifted, format));
    const TriMesh m = load_mesh(p);
    EXPECT_EQ(m.V.rows(), 8) << format;
    const MassProperties mp = mesh_mass_properties(m);
    EXPECT_NEAR(mp.volume, 27.0, 1e-9) << format;
    EXPECT_NEAR(mp.center_of_mass.x(), 11.5, 1e-9) << format;
    EXPECT_NEAR(mp.center_of_mass.z(), 31.5, 1e-9) << format;
  }
}

/// The message of the runtime_error that reading `bytes` as `name` throws ("" if none).
std::string refusal(const std::string& name, const std::string& bytes) {
  try {
    (void)read_mesh(temp_file(name, bytes));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Counts a file cannot hold, truncated data and corrupt indices are refused naming the file and
// what is wrong, at once: assimp alone took 11.7 GB and 63 s on the 300-million-vertex header,
// ran 145 s on the ASCII one, and crashed in its post-processing on the corrupt index.
TEST(MeshIo, LyingCountsTruncationAndCorruptIndicesAreRefusedQuickly) {
  const TriMesh box = testing::box(1, 2, 3);
  const std::string le = ply_file(box, "binary_little_endian", "\n");
  auto with = [](std::string s, const std::string& from, const std::string& to) {
    return s.replace(s.find(from), from.size(), to);
  };
  const std::string lying = with(le, "element vertex 8", "element vertex 300000000");
  EXPECT_NE(refusal("lying.ply", lying).find("declares 300000000 vertex items"), std::string::npos)
      << refusal("lying.ply", lying);
  EXPECT_NE(refusal("lying.ply", lying).find("gangue_clump_lying.ply"), std::string::npos);
  const std::string ascii_lying =
      with(ply_file(box, "ascii", "\n"), "element vertex 8", "element vertex 30000000");
  EXPECT_NE(refusal("lying_ascii.ply", ascii_lying).find("truncated"), std::string::npos)
      << refusal("lying_ascii.ply", ascii_lying);
  const std::string truncated = le.substr(0, le.size() - 30);
  EXPECT_NE(refusal("truncated.ply", truncated).find("face 9: a list of 3 items does not fit"),
            std::string::npos)
      << refusal("truncated.ply", truncated);
  const std::size_t faces = le.size() - 12 * 13;  // each face: a uchar count and 3 ints
  std::string long_list = le;
  long_list[faces] = char(255);
  EXPECT_NE(refusal("long_list.ply", long_list).find("a list of 255 items does not fit"),
            std::string::npos)
      << refusal("long_list.ply", long_list);
  std::string corrupt = le;
  const std::int32_t far = 99999;
  std::memcpy(&corrupt[faces + 1], &far, 4);
  EXPECT_NE(refusal("corrupt.ply", corrupt).find("refers to vertex 99999 of 8"), std::string::npos)
      << refusal("corrupt.ply", corrupt);
  std::string off = "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i) off += "0.0 0.0 0.0\n";
  for (int f = 0; f < 4; ++f) off += "3 0 1 2\n";
  EXPECT_NE(refusal("truncated.off", off).find("ends after 4 of 12 faces"), std::string::npos)
      << refusal("truncated.off", off);
  EXPECT_NE(refusal("lying.off", "OFF\n3000000000 1 0\n0 0 0\n").find("3000000000 vertices"),
            std::string::npos);
  // assimp alone reads this face as a triangle.
  const std::string bad_index = "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 9\n";
  EXPECT_NE(refusal("bad_index.off", bad_index).find("line 7: vertex index 9 is not one of the 4"),
            std::string::npos)
      << refusal("bad_index.off", bad_index);
  EXPECT_NE(refusal("header.ply", "ply\nformat ascii 1.0\nelement vertex 2\n").find("end_header"),
            std::string::npos);
  EXPECT_NE(refusal("empty.stl", "").find("empty file"), std::string::npos);
  // assimp 5.2.5 leaks the mesh it was building on a value that is not a number (#5717): the
  // fuzzer's input, one corrupt byte in an x coordinate.
  const std::string garbled = with(ply_file(box, "ascii", "\n"), "\n0 0 0 ", "\n\xff 0 0 ");
  EXPECT_NE(refusal("garbled.ply", garbled).find("vertex 0 of 8: '\\xff' is not a number"),
            std::string::npos)
      << refusal("garbled.ply", garbled);
  EXPECT_NE(refusal("nan.ply", with(ply_file(box, "ascii", "\n"), "\n0 0 0 ", "\nnan 0 0 "))
                .find("non-finite"),
            std::string::npos);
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

// libFuzzer target: arbitrary bytes as a mesh file. The first byte picks the format (OBJ, OFF,
// PLY, STL; all through assimp, PLY and OFF after our pre-checks), the rest is the file. Every
// input must be read and checked (validate_mesh, with the CGAL repair on small meshes) or refused
// with one of our exceptions; nothing may crash, hang or leak.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "clump/mesh.hpp"
#include "clump/mesh_io.hpp"

namespace {
constexpr const char* kFormats[] = {"obj", "off", "ply", "stl"};
// Hole filling (Liepa 2003) is cubic in a hole's border length: repair only small meshes so
// that every input runs in milliseconds.
constexpr int kMaxFacesToRepair = 200;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string format = kFormats[data[0] % 4];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  clump::TriMesh mesh;
  try {
    mesh = clump::read_mesh_from_memory(bytes, format, "fuzz." + format);
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    (void)clump::validate_mesh(mesh, "fuzz." + format);
  } catch (const std::invalid_argument&) {
  }
  if (mesh.F.rows() <= kMaxFacesToRepair) {
    try {
      (void)clump::validate_mesh(mesh, "fuzz." + format, clump::RepairOptions{true});
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}

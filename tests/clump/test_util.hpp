#pragma once
// Small meshes with closed-form properties for the clump tests.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "clump/mesh.hpp"

namespace clump::testing {

/// Axis-aligned box [0, a] x [0, b] x [0, c], 12 outward triangles.
inline TriMesh box(double a, double b, double c) {
  TriMesh m;
  m.V.resize(8, 3);
  m.V << 0, 0, 0, a, 0, 0, a, b, 0, 0, b, 0, 0, 0, c, a, 0, c, a, b, c, 0, b, c;
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6,
      3, 0, 4, 3, 4, 7;
  return m;
}

/// ../shared/data/meshes beside the project (CI), or $GANGUE_SHARED_DIR/data/meshes.
inline std::filesystem::path shared_meshes() {
  const char* env = std::getenv("GANGUE_SHARED_DIR");
  return std::filesystem::path(env && *env ? env : GANGUE_SHARED_DIR) / "data" / "meshes";
}

}  // namespace clump::testing

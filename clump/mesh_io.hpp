#pragma once
/// \file Reading surface meshes (STL, OBJ, PLY, OFF and whatever assimp reads) into plain
/// V/F data, and writing them through assimp. CGAL and assimp stay in mesh_io.cpp.

#include <filesystem>
#include <string>

#include "clump/mesh.hpp"

namespace clump {

/// Reads a triangle mesh, in the file's own units. PLY, OBJ and OFF go through CGAL's
/// readers, which keep coordinates in double (assimp's are float32, and rounding a scanned
/// stone to float32 can make it non-manifold once re-welded); STL (float32 by format) and every
/// other format assimp knows go through assimp. Polygons are split into triangle fans;
/// coincident vertices are welded. The mesh is not checked: see load_mesh.
/// \throws std::runtime_error naming the file when it is missing or cannot be parsed.
TriMesh read_mesh(const std::filesystem::path& file);

/// read_mesh, then validate_mesh (checks, optional CGAL repair).
/// \throws std::runtime_error (unreadable) or std::invalid_argument (bad surface), naming
///         the file.
TriMesh load_mesh(const std::filesystem::path& file, const RepairOptions& options = {});

/// Reads a mesh with assimp only (float32 coordinates), for formats CGAL does not read.
/// \throws std::runtime_error naming the file.
TriMesh read_mesh_assimp(const std::filesystem::path& file);

/// Encodes a mesh with assimp's exporter. format: "stl" (binary STL), "stla" (ASCII STL),
/// "obj" or "ply" (binary). \returns the file's bytes. \throws std::runtime_error.
std::string encode_mesh(const TriMesh& mesh, const std::string& format);

}  // namespace clump

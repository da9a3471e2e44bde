#pragma once
/// \file Reading surface meshes (STL, OBJ, PLY, OFF and whatever assimp reads) into plain
/// V/F data, and writing them through assimp. CGAL and assimp stay in mesh_io.cpp.

#include <filesystem>
#include <string>
#include <string_view>

#include "clump/mesh.hpp"

namespace clump {

/// Reads a triangle mesh, in the file's own units. PLY (ASCII or binary) and ASCII OFF go
/// through our own readers and OBJ through CGAL's, all in double (assimp's are float32, and
/// rounding a scanned stone to float32 can make it non-manifold once re-welded); STL (float32 by
/// format) and every other format assimp knows go through assimp. Polygons are split into
/// triangle fans; coincident vertices are welded. The mesh is not checked: see load_mesh.
/// \throws std::runtime_error naming the file when it is missing or cannot be parsed
///         (including counts the file cannot hold, indices past the vertices, non-finite
///         coordinates).
TriMesh read_mesh(const std::filesystem::path& file);

/// Decodes a mesh held in memory as read_mesh decodes a file (used by the mesh fuzzer, and for
/// meshes that arrive without a file). `format` is the file extension, with or without its dot:
/// "ply", "obj", "off" as read_mesh reads them, anything else ("stl", ...) through assimp with the
/// format as its hint. Formats that refer to other files (an OBJ's .mtl) read only this one.
/// \param name  names the source in messages
/// \throws std::runtime_error naming `name` when the bytes cannot be parsed.
TriMesh read_mesh_from_memory(std::string_view bytes, const std::string& format,
                              const std::string& name);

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

#pragma once
/// \file Reading surface meshes (STL, OBJ, PLY, OFF, glTF, 3MF: whatever assimp reads) into
/// plain V/F data, and writing them through assimp. assimp stays in mesh_io.cpp.

#include <filesystem>
#include <string>
#include <string_view>

#include "clump/mesh.hpp"

namespace clump {

/// Reads a triangle mesh, in the file's own units, through assimp: PLY (ASCII, binary in either
/// byte order, any line end), OBJ, STL, OFF, glTF, 3MF and every other format assimp knows.
/// Coordinates are assimp's float32, widened to double (the shared scanned meshes keep their
/// volume to 1e-8). A PLY or OFF is first walked against its declared counts (see mesh_io.cpp:
/// assimp trusts them); polygons are split into triangle fans; coincident vertices are welded.
/// The mesh is not checked: see load_mesh.
/// \throws std::runtime_error naming the file when it is missing or cannot be parsed
///         (including counts the file cannot hold, indices past the vertices, non-finite
///         coordinates).
TriMesh read_mesh(const std::filesystem::path& file);

/// Decodes a mesh held in memory as read_mesh decodes a file (used by the mesh fuzzer, and for
/// meshes that arrive without a file). `format` is the file extension, with or without its dot,
/// given to assimp as its hint. Formats that refer to other files (an OBJ's .mtl) read only this.
/// \param name  names the source in messages
/// \throws std::runtime_error naming `name` when the bytes cannot be parsed.
TriMesh read_mesh_from_memory(std::string_view bytes, const std::string& format,
                              const std::string& name);

/// read_mesh, then validate_mesh (checks, optional CGAL repair).
/// \throws std::runtime_error (unreadable) or std::invalid_argument (bad surface), naming
///         the file.
TriMesh load_mesh(const std::filesystem::path& file, const RepairOptions& options = {});

/// Encodes a mesh with assimp's exporter. format: "stl" (binary STL), "stla" (ASCII STL),
/// "obj", "ply" (binary) or "glb" (binary glTF 2; assimp 5.2.5 writes a 3MF without its mesh).
/// \returns the file's bytes. \throws std::runtime_error.
std::string encode_mesh(const TriMesh& mesh, const std::string& format);

}  // namespace clump

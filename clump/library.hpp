#pragma once
/// \file Reading the shape library (`library.json` written by `gangue shape`, issue 4): per
/// size class and shape class the count, number ratio, mean dimensions L >= I >= S [mm] and
/// optionally representative outlines [mm].

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "clump/parametric.hpp"

namespace clump {

/// One (size class, shape class) cell of a shape library.
struct LibraryEntry {
  std::string size_class;  ///< label, e.g. "10-20" (mm)
  ShapeClass shape = ShapeClass::kEllipsoid;
  int count = 0;                              ///< particles measured (0 if absent)
  double ratio = 0.0;                         ///< number ratio within the library (0 if absent) [-]
  double L_mm = 0, I_mm = 0, S_mm = 0;        ///< mean long, intermediate, short dimension [mm]
  std::vector<Eigen::MatrixX2d> outlines_mm;  ///< representative outlines (#P by 2) [mm]
};

/// Reads a library.json. The layout is found by walking the document: any object carrying a
/// shape class ("shape_class", "class" or "shape", or its key in a parent object) and mean
/// dimensions is an entry. Dimensions are read from "mean_dimensions_mm" ({"L","I","S"} or
/// [L, I, S]), "dimensions_mm", or "L_mm"/"I_mm"/"S_mm" (also "mean_L_mm", ...); the size
/// class from "size_class" (string, or [lo, hi] mm) on the entry or its nearest ancestor,
/// else the ancestor's key. Counts from "count"/"n", ratio from "ratio"/"number_ratio"/
/// "fraction", outlines from "representative_outlines"/"outlines" (arrays of [x, y] points,
/// or {"x": [...], "y": [...]}). Dimensions are sorted so that L >= I >= S.
/// Entries with count 0 (explicitly) are skipped.
/// \throws std::runtime_error (unreadable, not JSON) or std::invalid_argument (no entry, bad
///         dimensions), naming the file.
std::vector<LibraryEntry> read_shape_library(const std::filesystem::path& file);

}  // namespace clump

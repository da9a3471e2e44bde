#pragma once
/// \file The shape-library record (per sieve class and shape class: counts, number ratios,
/// mean dimensions and indices, representative outlines) with the one writer and reader of
/// its file, `library.json` (schema "gangue.shape.library/1", lengths in mm; described in
/// shape/README.md). `gangue shape` writes it; `gangue clump`, `gangue compress` and
/// `gangue run` read it through read_library and nothing else.

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/shape_class.hpp"

namespace core {

/// A closed outline: points (x, y) [mm].
using OutlineMm = std::vector<std::array<double, 2>>;

/// Label of sieve class k of the edges [m]: "10-20 mm" (edges printed in mm to 0.1 mm),
/// "over 40 mm" for k = -1 or past the last edge, "unscaled" for k = -2.
std::string sieve_class_name(const std::vector<double>& edges_m, int k);

/// A measured particle chosen to stand for its cell, with what clump/ needs to build its
/// surface (the study's "closed curves stacked into a surface").
struct Representative {
  std::string photo;     ///< source photograph, file name
  int particle_id = -1;  ///< its id in that photograph (particles.csv, labels/)
  int harmonics = 0;     ///< complex Fourier harmonics of plan_mm (shape::fit_fourier_outline)
  double weight = 0;     ///< share of the cell's members nearest to it [-]; the weights sum to 1
  double L_mm = 0, I_mm = 0, S_mm = 0;  ///< its L >= I [mm]; S [mm], NaN if unknown
  /// Plan outline rebuilt from its Fourier series [mm]: centred, long axis along x, ccw.
  OutlineMm plan_mm;
  /// Side-view silhouette [mm]: centred, long axis along x, S along y (up), ccw; empty if the
  /// particle had no side view.
  OutlineMm side_mm;
};

/// One (sieve class, shape class) cell. Lengths are kept in mm, as the file holds them, so
/// that reading and writing a library changes no byte (a metre conversion and back would
/// change the last digit of about one length in nine).
struct LibraryEntry {
  std::string size_class;  ///< sieve_class_name of the library's edges
  ShapeClass shape = ShapeClass::kEllipsoid;
  int count = 0;
  double fraction_of_size_class = 0;                   ///< count / particles in this size class [-]
  double fraction_of_all = 0;                          ///< count / all particles [-]
  double mean_L_mm = 0, mean_I_mm = 0, mean_S_mm = 0;  ///< mean L >= I >= S [mm]; NaN unknown
  double mean_elongation = 0, mean_flatness = 0, mean_circularity = 0, mean_solidity = 0,
         mean_roundness = 0, mean_angularity = 0, mean_rectangularity = 0;  ///< [-], NaN unknown
  /// Representative plan outlines [mm], each centred, long axis along x, counter-clockwise
  /// (the representatives' plan_mm, in the same order).
  std::vector<OutlineMm> outlines_mm;
  /// Up to n measured particles chosen to span the cell's spread of elongation, flatness and
  /// roundness (shape::build_library). Absent in libraries written before they were kept.
  std::vector<Representative> representatives;
};

/// The whole library.
struct ShapeLibrary {
  std::vector<double> sieve_edges_mm;  ///< increasing [mm]
  int n_particles = 0;
  /// Number fractions over the five classes, ShapeClass order [-].
  std::array<double, kNumShapeClasses> shape_ratio{};
  bool thickness_known = false;  ///< false: sheets could not be separated (plan view only)
  std::vector<LibraryEntry> entries;
  std::vector<std::string> notes;

  /// Sieve class index of entry e: k with sieve_class_name(edges, k) == e.size_class, -1
  /// oversize, -2 unscaled (or a label matching no class).
  int size_index(const LibraryEntry& e) const;
  /// Sieve edges in metres.
  std::vector<double> sieve_edges_m() const;
};

/// library.json text. Byte-stable: the same record gives the same bytes.
std::string library_to_json(const ShapeLibrary& lib);
/// Parses library_to_json's output; `where` names the file in messages.
/// \throws std::invalid_argument for malformed text, another schema, or a missing or
/// malformed field (naming it).
ShapeLibrary library_from_json(const std::string& text, std::string_view where = "library.json");
/// Reads a library.json file. \throws as read_json_file and library_from_json.
ShapeLibrary read_library(const std::filesystem::path& file);

}  // namespace core

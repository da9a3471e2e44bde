#pragma once
/// \file Sieve classes and building the shape library from classified particles: per size
/// class and shape class, counts, number ratios, mean dimensions and indices and
/// representative outlines. The record and its file (library.json; schema in shape/README.md)
/// are core/shape_library.hpp's.

#include <array>
#include <string>
#include <vector>

#include "core/shape_library.hpp"
#include "shape/classify.hpp"
#include "shape/contour.hpp"

namespace shape {

/// Square-mesh sieve classes by aperture: class k holds sizes in [edges[k], edges[k+1]).
/// A particle's sieve size is its intermediate dimension I (it passes an aperture a when
/// I < a for a square mesh, the usual convention for gravel).
struct SieveClasses {
  std::vector<double> edges_m{0.0, 0.010, 0.020, 0.030, 0.040};  ///< increasing [m]
  /// Index of the class holding size_m [m], or -1 below the first / at or above the last edge.
  int index_of(double size_m) const;
  /// "0-10 mm" style name of class k; "over 40 mm" for k = -1 with size above, "unscaled" for
  /// k = -2.
  std::string name(int k) const;
};
/// \throws std::invalid_argument unless there are >= 2 strictly increasing, >= 0 edges.
void validate(const SieveClasses& s);
/// Parses "0,10,20,30,40" (mm). \throws std::invalid_argument naming the text.
SieveClasses parse_sieve_mm(const std::string& text);

/// One classified particle as the library needs it (SI units; NaN where unknown).
struct LibraryParticle {
  int size_class = -2;  ///< SieveClasses index, -1 oversize, -2 unscaled
  ShapeClass shape = ShapeClass::kEllipsoid;
  double length_m = 0;     ///< L [m]
  double width_m = 0;      ///< I [m]
  double thickness_m = 0;  ///< S [m], NaN if unknown
  double elongation = 0, flatness = 0, circularity = 0, solidity = 0, roundness = 0, angularity = 0,
         rectangularity = 0;  ///< [-]
  Outline outline_m;          ///< plan outline [m] (any position and orientation)
  Outline side_outline_m;     ///< side-view silhouette [m] (image frame, y down); empty if none
  std::string photo;          ///< source photograph, for the representatives' record
  int id = -1;                ///< its id in that photograph
};

/// The library record and its one reader and writer (library.json) are core's:
/// core/shape_library.hpp.
using core::LibraryEntry;
using Library = core::ShapeLibrary;

/// Up to n members chosen to span a cell: the one nearest the cell's mean (elongation I/L,
/// flatness S/I, roundness; a NaN flatness counts as 0), then repeatedly the one farthest (in
/// that Euclidean space) from those chosen (farthest-point sampling; ties to the earlier).
/// Returns indices into `members` in the order chosen, and in `weight` (same order) the share
/// of the members nearer to each chosen one than to any other (ties to the earlier).
std::vector<int> choose_representatives(const std::vector<const LibraryParticle*>& members, int n,
                                        std::vector<double>* weight = nullptr);

/// Builds the library: per cell, counts, means and up to n_outlines representatives
/// (choose_representatives), each with its plan outline rebuilt from its Fourier series by
/// fit_fourier_outline's rule (deviation <= 1.5 % of d_eq, area within 0.5 %) and its side
/// silhouette where it had one (mirrored along x if that matches the plan's width profile
/// better). \throws std::invalid_argument for invalid sieve classes.
Library build_library(const std::vector<LibraryParticle>& particles, const SieveClasses& sieve,
                      int n_outlines = 3);

}  // namespace shape

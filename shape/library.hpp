#pragma once
/// \file Sieve classes and the shape library: per size class and shape class, counts, number
/// ratios, mean dimensions and indices and representative outlines, as read by the clump
/// pipeline and the particle factory (library.json; schema in shape/README.md).

#include <array>
#include <string>
#include <vector>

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
};

/// One (size class, shape class) cell of the library.
struct LibraryEntry {
  std::string size_class;  ///< SieveClasses::name
  ShapeClass shape = ShapeClass::kEllipsoid;
  int count = 0;
  double fraction_of_size_class = 0;  ///< count / particles in this size class [-]
  double fraction_of_all = 0;         ///< count / all particles [-]
  double mean_length_m = 0, mean_width_m = 0, mean_thickness_m = 0;  ///< [m]; S NaN if unknown
  double mean_elongation = 0, mean_flatness = 0, mean_circularity = 0, mean_solidity = 0,
         mean_roundness = 0, mean_angularity = 0, mean_rectangularity = 0;  ///< [-]
  /// Up to n representative outlines: the particles nearest the cell's mean (elongation,
  /// rectangularity, roundness), each centred on its centroid, long axis along x,
  /// counter-clockwise (y up), resampled to 64 points [m].
  std::vector<Outline> outlines_m;
};

/// The whole library.
struct Library {
  std::vector<double> sieve_edges_m;  ///< [m]
  int n_particles = 0;
  /// Number fractions over the five classes in the order ellipsoid, cone, sheet, prism,
  /// cylinder (the source study's 3 : 1.2 : 2.3 : 1.5 : 2 order).
  std::array<double, kNumShapeClasses> shape_ratio{};
  bool thickness_known = false;  ///< false: sheets could not be separated (plan view only)
  std::vector<LibraryEntry> entries;
  std::vector<std::string> notes;
};

/// Builds the library. \throws std::invalid_argument for invalid sieve classes.
Library build_library(const std::vector<LibraryParticle>& particles, const SieveClasses& sieve,
                      int n_outlines = 3);

/// library.json text (schema "gangue.shape.library/1", lengths in mm). See shape/README.md.
std::string library_to_json(const Library& lib);
/// Parses library_to_json's output back (lengths to metres).
/// \throws std::invalid_argument for malformed text or another schema.
Library library_from_json(const std::string& text);

}  // namespace shape

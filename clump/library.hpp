#pragma once
/// \file Surfaces for the cells of a shape library (`library.json` from `gangue shape`, read by
/// core/shape_library.hpp): the dimensions L >= I >= S a cell's surface takes when the
/// photographs measured all three, and when they measured only proportions.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "clump/mesh.hpp"
#include "core/shape_library.hpp"

namespace clump {

/// Length given to a cell without a scale (unscaled photos) [mm]. The DEM factory rescales
/// templates to the grading, so only the proportions matter there.
inline constexpr double kUnscaledLength_mm = 10.0;

/// Typical S/I of a class when no side view or thickness measured it (plan views only):
/// sheet 0.3, cylinder 1.0, the others 0.75 [-].
double unmeasured_flatness(core::ShapeClass c);

/// Dimensions (L, I, S), sorted L >= I >= S [mm], of the surface for library cell e: its mean
/// dimensions when all three are known; else from its mean indices: L measured or
/// kUnscaledLength_mm, I measured or elongation x L, S = flatness x I (or
/// unmeasured_flatness). std::nullopt for a cell with neither (no positive elongation) or
/// with count 0.
/// \throws std::invalid_argument naming `where`, the class and the size class when the
/// dimensions are not > 0.
std::optional<Eigen::Vector3d> cell_dimensions_mm(const core::LibraryEntry& e,
                                                  const std::string& where);

/// Superellipse exponent of a class's cross-section in representative_surface: 2 (an ellipse)
/// for ellipsoid, cone and cylinder, 1 (a rhombus: an angular section) for a prism, 8 (a
/// rectangle with rounded corners) for a sheet.
double section_exponent(core::ShapeClass c);

/// The closed surface of a measured representative r of cell e [mm], long axis along x: the
/// intersection of the extrusions of its Fourier-rebuilt plan outline (x, y) and its side
/// silhouette (x, z) where it had a side view (the side's x range stretched onto the plan's),
/// else of the plan and the plan's own width profile scaled to the thickness S (r's S, else
/// the cell's mean S, else unmeasured_flatness x I): a section at x is as thick as it is wide,
/// times S / I. Cross-sections have the class's section_exponent (loft_silhouettes, 48 x 48).
/// \throws std::invalid_argument naming `where`, the cell and the particle for an unusable
/// outline (fewer than 3 points, no area, no thickness).
TriMesh representative_surface(const core::Representative& r, const core::LibraryEntry& e,
                               const std::string& where);

}  // namespace clump

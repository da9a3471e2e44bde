#pragma once
/// \file Surfaces for the cells of a shape library (`library.json` from `gangue shape`, read by
/// core/shape_library.hpp): the dimensions L >= I >= S a cell's surface takes when the
/// photographs measured all three, and when they measured only proportions.

#include <Eigen/Core>
#include <optional>
#include <string>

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

}  // namespace clump

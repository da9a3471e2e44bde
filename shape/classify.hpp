#pragma once
/// \file Classification of particles into the five shape classes of the source study (cone,
/// prism, ellipsoid, sheet, cylinder) by documented rules on plan-view and side-view indices,
/// with a confidence and an explicit list of the classes the data cannot separate.
///
/// Rules (memberships are linear ramps, so each score is in [0, 1] and explainable):
/// * plan outline from rectangularity rho = A / (L I): triangular (rho <= 0.62 full, fading to
///   0 at 0.70), box-like (0 at 0.82 rising to 1 at 0.88), oval in between (an ellipse has
///   pi/4 = 0.785, a triangle 0.5, a rectangle 1);
/// * slender from elongation I/L (1 at <= 0.45, 0 at >= 0.60): a slender box is a cylinder,
///   a stocky box a prism; triangular -> cone; oval -> ellipsoid;
/// * side view (if given): the same three outline memberships from the side silhouette's
///   rectangularity, averaged with the plan ones;
/// * plan Fourier harmonics (if given): Bowman et al.'s (2001) triangularity |Z_-2|/|Z_1| and
///   squareness |Z_-3|/|Z_1| (shape/fourier_descriptors.hpp; an equilateral triangle has 1/4, a
///   square 1/9, an ellipse 0 for both) give a second triangular/oval/box membership:
///   triangular from 0 at 0.08 to 1 at 0.16, box from 0 at 0.012 to 1 at 0.03 (of what is not
///   triangular), oval the rest. It joins the rectangularity membership with weight 1/3, so it
///   decides where rectangularity sits between its ramps and cannot overturn a clear
///   rectangularity alone. The ramps lie between the classes' medians on the synthetic set
///   (shape/synthetic.hpp, a seed other than the test's): triangularity 0.22 for cones, <= 0.013
///   for the others; squareness 0.10 for prisms, 0.04 for cylinders, 0.006 for ellipsoids;
/// * sheet from flatness S/I (1 at <= 0.45, 0 at >= 0.60), scaling every other score by
///   (1 - sheet). Without a thickness, sheet cannot be scored: the result names it in
///   cannot_tell_apart instead of guessing.
/// Confidence = best score / sum of scores.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/shape_class.hpp"

namespace shape {

/// The five classes, their order and names: core/shape_class.hpp (the one definition).
using core::kNumShapeClasses;
using core::ShapeClass;
using core::to_string;

/// What the classifier looks at. NaN marks a missing value.
struct ClassifierInput {
  double elongation = 0;           ///< plan I/L [-]
  double rectangularity = 0;       ///< plan A / (L I) [-]
  double flatness = 0;             ///< S/I [-]; NaN without thickness or side view
  double side_rectangularity = 0;  ///< side-view silhouette A / (L I) [-]; NaN without side view
  double triangularity = std::nan("");  ///< plan |Z_-2| / |Z_1| [-]; NaN: not used
  double squareness = std::nan("");     ///< plan |Z_-3| / |Z_1| [-]; NaN: not used
};

/// Result for one particle.
struct Classification {
  ShapeClass shape = ShapeClass::kEllipsoid;
  double confidence = 0;                          ///< best / sum of scores [-], in (0, 1]
  std::array<double, kNumShapeClasses> scores{};  ///< per class, ShapeClass order [-]
  /// Classes the available data cannot separate from `shape` (sheet without a thickness;
  /// any class scoring at least half the best).
  std::vector<ShapeClass> cannot_tell_apart;
  std::string reason;  ///< one line: the deciding values
};

/// Applies the rules above. \throws std::invalid_argument if elongation or rectangularity is
/// not finite, or if only one of triangularity and squareness is given.
Classification classify(const ClassifierInput& in);

}  // namespace shape

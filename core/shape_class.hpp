#pragma once
/// \file The five particle shape classes of the source study, in the one order every module
/// and file uses (the order of the study's shape ratio 3 : 1.2 : 2.3 : 1.5 : 2): ellipsoid,
/// cone, sheet, prism, cylinder. Names, parsing and the classes' default proportions live
/// here and nowhere else.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace core {

/// The five classes; the value is the index in every per-class array and list.
enum class ShapeClass { kEllipsoid = 0, kCone = 1, kSheet = 2, kPrism = 3, kCylinder = 4 };
inline constexpr int kNumShapeClasses = 5;
/// Every class, in order.
inline constexpr std::array<ShapeClass, kNumShapeClasses> kShapeClasses = {
    ShapeClass::kEllipsoid, ShapeClass::kCone, ShapeClass::kSheet, ShapeClass::kPrism,
    ShapeClass::kCylinder};

/// "ellipsoid", "cone", "sheet", "prism", "cylinder".
std::string_view shape_name(ShapeClass c);
/// std::string form of shape_name (for concatenation).
std::string to_string(ShapeClass c);
/// "ellipsoid, cone, sheet, prism, cylinder" (for messages and help texts).
std::string shape_class_list();
/// Parses a class name, case-insensitive; also the study's adjectives ("conical",
/// "prismatic", "ellipsoidal", "cylindrical") and "plate", "flat", "flaky" for sheet.
/// \throws std::invalid_argument naming the text and listing the five names.
ShapeClass parse_shape_class(std::string_view name);
/// As parse_shape_class, without throwing.
std::optional<ShapeClass> try_parse_shape_class(std::string_view name);

/// A class's typical proportions, used where nothing measured them.
struct ShapeProportions {
  double elongation = 1.5;  ///< L / I [-], >= 1
  double flatness = 0.7;    ///< S / I [-], in (0, 1]
};
/// Default proportions L/I, S/I of class c, written once (here). Source: chosen by hand for
/// the source study's class descriptions (it publishes no per-class means): an ellipsoid
/// 1.4 / 0.8, a cone 1.6 / 0.8, a sheet 1.6 / 0.5 (flat: S/I at or below the 0.45-0.60 ramp
/// of shape/classify.hpp scores mostly sheet), a stocky prism 1.5 / 0.7, a slender cylinder
/// 1.8 / 0.9 with a near-round section. Measured proportions (a shape library) replace them.
ShapeProportions default_proportions(ShapeClass c);

}  // namespace core

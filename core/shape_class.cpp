#include "core/shape_class.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace core {

std::string_view shape_name(ShapeClass c) {
  switch (c) {
    case ShapeClass::kEllipsoid:
      return "ellipsoid";
    case ShapeClass::kCone:
      return "cone";
    case ShapeClass::kSheet:
      return "sheet";
    case ShapeClass::kPrism:
      return "prism";
    case ShapeClass::kCylinder:
      return "cylinder";
  }
  return "?";
}

std::string to_string(ShapeClass c) { return std::string(shape_name(c)); }

std::string shape_class_list() {
  std::string s;
  for (ShapeClass c : kShapeClasses) s += (s.empty() ? "" : ", ") + to_string(c);
  return s;
}

std::optional<ShapeClass> try_parse_shape_class(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  for (ShapeClass c : kShapeClasses)
    if (s == shape_name(c)) return c;
  if (s == "ellipsoidal") return ShapeClass::kEllipsoid;
  if (s == "conical") return ShapeClass::kCone;
  if (s == "plate" || s == "flat" || s == "flaky") return ShapeClass::kSheet;
  if (s == "prismatic") return ShapeClass::kPrism;
  if (s == "cylindrical") return ShapeClass::kCylinder;
  return std::nullopt;
}

ShapeClass parse_shape_class(std::string_view name) {
  if (auto c = try_parse_shape_class(name)) return *c;
  throw std::invalid_argument("unknown shape class '" + std::string(name) + "' (expected " +
                              shape_class_list() + ")");
}

ShapeProportions default_proportions(ShapeClass c) {
  switch (c) {
    case ShapeClass::kEllipsoid:
      return {1.4, 0.8};
    case ShapeClass::kCone:
      return {1.6, 0.8};
    case ShapeClass::kSheet:
      return {1.6, 0.5};
    case ShapeClass::kPrism:
      return {1.5, 0.7};
    case ShapeClass::kCylinder:
      return {1.8, 0.9};
  }
  return {};
}

}  // namespace core

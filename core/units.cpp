#include "core/units.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <stdexcept>

namespace core {
namespace {

const std::map<Unit, std::vector<UnitDef>>& unit_table() {
  static const std::map<Unit, std::vector<UnitDef>> t = {
      {Unit::kNone, {{"", 1.0}, {"%", 0.01}}},
      {Unit::kLength,
       {{"m", 1.0},
        {"mm", 1e-3},
        {"cm", 1e-2},
        {"um", 1e-6},
        {"µm", 1e-6},
        {"km", 1e3},
        {"in", 0.0254},
        {"ft", 0.3048}}},
      {Unit::kTime, {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"min", 60.0}, {"h", 3600.0}}},
      {Unit::kVelocity, {{"m/s", 1.0}, {"mm/s", 1e-3}, {"mm/min", 1e-3 / 60.0}}},
      {Unit::kAcceleration, {{"m/s^2", 1.0}, {"m/s2", 1.0}}},
      {Unit::kPressure, {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}}},
      {Unit::kDensity, {{"kg/m^3", 1.0}, {"kg/m3", 1.0}, {"g/cm^3", 1e3}, {"g/cm3", 1e3}}},
      {Unit::kMass, {{"kg", 1.0}, {"g", 1e-3}, {"t", 1e3}}},
      {Unit::kForce, {{"N", 1.0}, {"kN", 1e3}}},
      {Unit::kAngularVelocity, {{"rad/s", 1.0}, {"rpm", 2.0 * std::numbers::pi / 60.0}}},
      {Unit::kAngle, {{"rad", 1.0}, {"deg", std::numbers::pi / 180.0}}},
  };
  return t;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

/// The message tail for a symbol not of `kind`: which kind it belongs to, if any.
std::string wrong_symbol(Unit kind, const std::string& sym) {
  for (const auto& [other, defs] : unit_table())
    for (const auto& d : defs)
      if (!d.symbol.empty() && sym == d.symbol)
        return "'" + sym + "' is the unit of " + std::string(unit_kind_name(other)) +
               "; expected " + std::string(unit_kind_name(kind)) + " (" + accepted_units(kind) +
               ")";
  return "unknown unit '" + sym + "'; expected " + std::string(unit_kind_name(kind)) + " (" +
         accepted_units(kind) + ")";
}

}  // namespace

const std::vector<UnitDef>& units_of(Unit kind) { return unit_table().at(kind); }

std::string_view unit_kind_name(Unit kind) {
  switch (kind) {
    case Unit::kNone:
      return "a plain number";
    case Unit::kLength:
      return "a length";
    case Unit::kTime:
      return "a time";
    case Unit::kVelocity:
      return "a velocity";
    case Unit::kAcceleration:
      return "an acceleration";
    case Unit::kPressure:
      return "a pressure or modulus";
    case Unit::kDensity:
      return "a density";
    case Unit::kMass:
      return "a mass";
    case Unit::kForce:
      return "a force";
    case Unit::kAngularVelocity:
      return "an angular velocity";
    case Unit::kAngle:
      return "an angle";
  }
  return "?";
}

std::string accepted_units(Unit kind) {
  std::string s;
  for (const auto& d : units_of(kind)) {
    if (d.symbol.empty()) continue;
    s += (s.empty() ? "" : ", ") + std::string(d.symbol);
  }
  return s.empty() ? "no unit" : s;
}

double unit_factor(Unit kind, std::string_view symbol) {
  const std::string sym = trim(symbol);
  for (const auto& d : units_of(kind))
    if (sym == d.symbol) return d.factor;
  throw std::invalid_argument(wrong_symbol(kind, sym));
}

double parse_quantity(std::string_view text, Unit kind, std::string_view where,
                      std::string_view default_symbol) {
  const std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin) {
    const std::string acc = accepted_units(kind);
    throw std::invalid_argument(
        std::string(where) + " = \"" + s + "\": not a number with a unit; expected " +
        std::string(unit_kind_name(kind)) + " such as \"4 " + acc.substr(0, acc.find(',')) + "\"");
  }
  std::string sym = trim(end);
  if (sym.empty() && !default_symbol.empty()) sym = default_symbol;
  for (const auto& d : units_of(kind))
    if (sym == d.symbol) return value * d.factor;
  throw std::invalid_argument(std::string(where) + " = \"" + s + "\": " + wrong_symbol(kind, sym));
}

double length_unit_to_m(std::string_view symbol) {
  if (symbol == "1" || symbol == "unitless" || symbol == "none") return 1.0;
  for (const auto& d : units_of(Unit::kLength))
    if (symbol == d.symbol) return d.factor;
  throw std::invalid_argument("length unit '" + std::string(symbol) + "': expected " +
                              accepted_units(Unit::kLength) + " or unitless");
}

}  // namespace core

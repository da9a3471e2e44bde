#pragma once
/// \file The one unit table: every unit symbol gangue accepts at its edges (config files,
/// command lines, mesh and template files, scale markers), its kind and its factor to SI.
/// Inside, everything is SI (m, kg, s, N, Pa, rad).

#include <string>
#include <string_view>
#include <vector>

namespace core {

/// Kind of physical quantity; decides the accepted units.
enum class Unit {
  kNone,             ///< dimensionless ("" or "%")
  kLength,           ///< m (mm, cm, um, km, in, ft)
  kTime,             ///< s (ms, us, min, h)
  kVelocity,         ///< m/s (mm/s, mm/min)
  kAcceleration,     ///< m/s^2
  kPressure,         ///< Pa (kPa, MPa, GPa)
  kDensity,          ///< kg/m^3 (g/cm^3)
  kMass,             ///< kg (g, t)
  kForce,            ///< N (kN)
  kAngularVelocity,  ///< rad/s (rpm)
  kAngle,            ///< rad (deg)
};

/// One accepted symbol: value_SI = value * factor.
struct UnitDef {
  std::string_view symbol;
  double factor;
};

/// The symbols of a kind, SI symbol first.
const std::vector<UnitDef>& units_of(Unit kind);
/// "a length", "a time", ... (for messages).
std::string_view unit_kind_name(Unit kind);
/// "m, mm, cm, um, ..." (for messages); "no unit" for kNone.
std::string accepted_units(Unit kind);

/// SI factor of `symbol` (exact match, e.g. "mm" -> 1e-3 for kLength).
/// \throws std::invalid_argument naming the symbol and listing the accepted ones (and the
/// kind the symbol belongs to, if another).
double unit_factor(Unit kind, std::string_view symbol);

/// Parses "<number> <unit>" (spaces optional, e.g. "4 mm", "15GPa", "0.3") into SI. A bare
/// number takes the kind's first symbol only for kNone; for other kinds a unit is required
/// unless `default_symbol` is given.
/// \throws std::invalid_argument starting with `where` = "TEXT": and saying what was expected.
double parse_quantity(std::string_view text, Unit kind, std::string_view where,
                      std::string_view default_symbol = {});

/// Metres per unit of a length symbol of the table (mesh files, template files, CLI), and
/// "1", "unitless", "none" = 1 for files whose coordinates carry no unit (taken as metres).
/// \throws std::invalid_argument listing the accepted symbols.
double length_unit_to_m(std::string_view symbol);

}  // namespace core

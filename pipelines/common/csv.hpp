#pragma once
/// \file CSV rows: one call per row, fields separated by commas. Floating-point values are
/// written with 9 significant digits (%.9g), enough to tell two runs apart in a text diff;
/// integers and strings as they are; a dem::Vec3 as three fields x, y, z.

#include <cstdio>
#include <ostream>
#include <string_view>
#include <type_traits>

#include "dem/vec3.hpp"

namespace pipelines {

inline void csv_field(std::ostream& o, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  o << buf;
}
inline void csv_field(std::ostream& o, const dem::Vec3& v) {
  csv_field(o, v.x);
  o << ',';
  csv_field(o, v.y);
  o << ',';
  csv_field(o, v.z);
}
inline void csv_field(std::ostream& o, std::string_view s) { o << s; }
template <class T>
requires std::is_integral_v<T>
void csv_field(std::ostream& o, T v) { o << v; }

/// Writes the fields separated by commas and ends the line.
template <class First, class... Rest>
void csv_row(std::ostream& o, const First& first, const Rest&... rest) {
  csv_field(o, first);
  ((o << ',', csv_field(o, rest)), ...);
  o << '\n';
}

}  // namespace pipelines

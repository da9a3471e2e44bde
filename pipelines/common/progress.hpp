#pragma once
/// \file Progress lines of the long pipeline runs (compress, repose): the callback that
/// receives them, wall-clock time since a mark, and printf-style formatting of numbers.

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

namespace pipelines {

/// Receives progress lines (the library never prints).
using ProgressFn = std::function<void(const std::string&)>;

using SteadyClock = std::chrono::steady_clock;

/// Wall-clock seconds since `t0` [s].
inline double seconds_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

/// `f` (a printf format with up to four double conversions) applied to a, b, c, d; the
/// result is cut at 255 characters.
inline std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

}  // namespace pipelines

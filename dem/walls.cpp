#include "dem/walls.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dem {

void validate(const Wall& w) {
  auto fail = [&](const char* field, double v, const char* expected) {
    std::ostringstream s;
    s << "wall '" << w.name << "': " << field << " = " << v << "; expected " << expected;
    throw std::invalid_argument(s.str());
  };
  const double len = norm(w.normal);
  if (!(std::abs(len - 1.0) < 1e-9)) fail("|normal|", len, "a unit vector");
  if (!is_finite(w.point)) fail("point", w.point.x, "finite coordinates");
  if (!is_finite(w.velocity)) fail("velocity", w.velocity.x, "finite components");
  if (w.kind == WallKind::kCylinder) {
    if (!(w.radius > 0.0)) fail("radius", w.radius, "> 0 m");
    if (!(w.length >= 0.0)) fail("length", w.length, ">= 0 m (0 = infinite)");
  } else if (!(w.radius >= 0.0)) {
    fail("radius", w.radius, ">= 0 m (0 = infinite plane)");
  }
}

}  // namespace dem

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
  } else if (!(w.radius >= 0.0) || !std::isfinite(w.radius)) {
    fail("radius", w.radius, ">= 0 m (0 = infinite plane)");
  }
  if (!(w.thickness >= 0.0) || !std::isfinite(w.thickness))
    fail("thickness", w.thickness, ">= 0 m");
  if (w.thickness > 0.0 && !(w.kind == WallKind::kPlane && w.radius > 0.0))
    fail("thickness", w.thickness, "0 except on a finite disc (a plane with radius > 0)");
  if (!(w.mass >= 0.0) || !std::isfinite(w.mass)) fail("mass", w.mass, ">= 0 kg (0 = infinite)");
  for (std::size_t k = 0; k < w.program.size(); ++k) {
    if (!std::isfinite(w.program[k].until) ||
        (k > 0 && !(w.program[k].until > w.program[k - 1].until)))
      fail("program.until", w.program[k].until, "finite times in increasing order [s]");
    if (!is_finite(w.program[k].velocity))
      fail("program.velocity", w.program[k].velocity.x, "finite components");
  }
  if (w.servo.enabled && !w.program.empty())
    fail("program", 1, "either a servo or a velocity program, not both");
  if (w.servo.enabled) {
    if (w.kind != WallKind::kPlane)
      fail("servo", 1, "a plane wall (cylinders are not servo-controlled)");
    if (!(w.servo.target_force >= 0.0) || !std::isfinite(w.servo.target_force))
      fail("servo.target_force", w.servo.target_force, ">= 0 N");
    if (!(w.servo.max_speed > 0.0) || !std::isfinite(w.servo.max_speed))
      fail("servo.max_speed", w.servo.max_speed, "> 0 m/s");
    if (!(w.servo.relaxation > 0.0 && w.servo.relaxation <= 1.0))
      fail("servo.relaxation", w.servo.relaxation, "a value in (0, 1]");
  }
}

}  // namespace dem

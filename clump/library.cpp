#include "clump/library.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace clump {

double unmeasured_flatness(core::ShapeClass c) {
  switch (c) {
    case core::ShapeClass::kSheet:
      return 0.3;
    case core::ShapeClass::kCylinder:
      return 1.0;
    default:
      return 0.75;
  }
}

std::optional<Eigen::Vector3d> cell_dimensions_mm(const core::LibraryEntry& e,
                                                  const std::string& where) {
  if (e.count == 0) return std::nullopt;
  auto known = [](double v) { return std::isfinite(v); };
  double d[3];
  if (known(e.mean_L_mm) && known(e.mean_I_mm) && known(e.mean_S_mm)) {
    d[0] = e.mean_L_mm, d[1] = e.mean_I_mm, d[2] = e.mean_S_mm;
  } else {
    if (!(e.mean_elongation > 0)) return std::nullopt;
    d[0] = known(e.mean_L_mm) ? e.mean_L_mm : kUnscaledLength_mm;
    d[1] = known(e.mean_I_mm) ? e.mean_I_mm : d[0] * e.mean_elongation;
    d[2] = d[1] * (e.mean_flatness > 0 ? e.mean_flatness : unmeasured_flatness(e.shape));
  }
  std::sort(d, d + 3, std::greater<double>());
  if (!(d[2] > 0) || !std::isfinite(d[0]))
    throw std::invalid_argument(where + ": " + core::to_string(e.shape) + " in size class " +
                                e.size_class + ": dimensions must be > 0 mm");
  return Eigen::Vector3d(d[0], d[1], d[2]);
}

}  // namespace clump

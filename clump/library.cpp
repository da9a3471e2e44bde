#include "clump/library.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "clump/parametric.hpp"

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

double section_exponent(core::ShapeClass c) {
  switch (c) {
    case core::ShapeClass::kPrism:
      return 1.0;
    case core::ShapeClass::kSheet:
      return 8.0;
    default:
      return 2.0;
  }
}

TriMesh representative_surface(const core::Representative& r, const core::LibraryEntry& e,
                               const std::string& where) {
  const std::string what = where + " [" + e.size_class + ", " + core::to_string(e.shape) +
                           "] particle " + std::to_string(r.particle_id) + " of " + r.photo;
  auto matrix = [&](const core::OutlineMm& o, const char* name) {
    if (o.size() < 3) throw std::invalid_argument(what + ": " + name + " outline has < 3 points");
    Eigen::MatrixX2d m(static_cast<Eigen::Index>(o.size()), 2);
    for (std::size_t i = 0; i < o.size(); ++i)
      m.row(static_cast<Eigen::Index>(i)) << o[i][0], o[i][1];
    double a = 0;  // shoelace
    for (Eigen::Index i = 0, n = m.rows(); i < n; ++i)
      a += m(i, 0) * m((i + 1) % n, 1) - m((i + 1) % n, 0) * m(i, 1);
    if (!(std::abs(a) > 0))
      throw std::invalid_argument(what + ": " + name + " outline has no area");
    return m;
  };
  const Eigen::MatrixX2d plan = matrix(r.plan_mm, "plan");
  const double px0 = plan.col(0).minCoeff(), px1 = plan.col(0).maxCoeff();
  Eigen::MatrixX2d side;
  if (!r.side_mm.empty()) {
    side = matrix(r.side_mm, "side");
    const double sx0 = side.col(0).minCoeff(), sx1 = side.col(0).maxCoeff();
    side.col(0) = ((side.col(0).array() - sx0) * ((px1 - px0) / (sx1 - sx0)) + px0).matrix();
  } else {
    const double width = plan.col(1).maxCoeff() - plan.col(1).minCoeff();
    double S = r.S_mm;
    if (!(S > 0)) S = e.mean_S_mm;
    if (!(S > 0)) S = unmeasured_flatness(e.shape) * width;
    if (!(S > 0)) throw std::invalid_argument(what + ": no thickness S");
    side = plan;
    const double yc = 0.5 * (plan.col(1).maxCoeff() + plan.col(1).minCoeff());
    side.col(1) = ((plan.col(1).array() - yc) * (S / width)).matrix();
  }
  return loft_silhouettes(plan, side, 48, 48, section_exponent(e.shape));
}

}  // namespace clump

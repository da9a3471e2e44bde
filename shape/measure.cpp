#include "shape/measure.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace shape {

ParticleMeasurement measure_particle(const DetectedParticle& p, double thickness_px,
                                     int n_fourier) {
  ParticleMeasurement m;
  m.indices_px = shape_indices(
      p.outline_px, thickness_px > 0 ? std::optional<double>(thickness_px) : std::nullopt,
      p.inscribed_radius_px > 0 ? p.inscribed_radius_px : -1.0);
  m.complex = complex_descriptors(p.outline_px, n_fourier);
  m.radial = radial_descriptors(p.outline_px, n_fourier);
  m.elliptic = elliptic_descriptors(p.outline_px, 10);
  return m;
}

SideView measure_side_view(const Outline& o) {
  SideView s;
  s.height_px = o.col(1).maxCoeff() - o.col(1).minCoeff();
  s.length_px = o.col(0).maxCoeff() - o.col(0).minCoeff();
  const Feret f = feret_diameters(o);  // the minimum-width box, as for the plan view
  s.rectangularity = area(o) / (std::max(f.orthogonal, f.min) * f.min);
  s.centroid_x_px = centroid(o).x();
  return s;
}

std::vector<int> pair_by_x_order(const std::vector<double>& plan_x,
                                 const std::vector<double>& side_x) {
  if (plan_x.size() != side_x.size())
    throw std::invalid_argument("plan view has " + std::to_string(plan_x.size()) +
                                " particles but side view has " + std::to_string(side_x.size()) +
                                "; cannot pair them by left-to-right order");
  std::vector<int> pi(plan_x.size()), si(side_x.size());
  std::iota(pi.begin(), pi.end(), 0);
  std::iota(si.begin(), si.end(), 0);
  std::sort(pi.begin(), pi.end(), [&](int a, int b) { return plan_x[a] < plan_x[b]; });
  std::sort(si.begin(), si.end(), [&](int a, int b) { return side_x[a] < side_x[b]; });
  std::vector<int> out(plan_x.size());
  for (std::size_t k = 0; k < pi.size(); ++k) out[pi[k]] = si[k];
  return out;
}

ShapeIndices to_metres(const ShapeIndices& px, double k) {
  ShapeIndices m = px;
  m.area *= k * k;
  for (double* v : {&m.perimeter, &m.equivalent_diameter, &m.length, &m.width, &m.thickness,
                    &m.feret_max, &m.feret_min, &m.inscribed_radius, &m.circumscribed_radius})
    *v *= k;
  return m;
}

}  // namespace shape

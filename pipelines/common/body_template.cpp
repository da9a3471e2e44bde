#include "pipelines/common/body_template.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pipelines {

dem::BodyTemplate to_body_template(const core::ClumpTemplateRecord& r) {
  dem::BodyTemplate t;
  t.name = r.name;
  for (const core::TemplateSphere& s : r.spheres) {
    t.centers.push_back({s.center[0], s.center[1], s.center[2]});
    t.radii.push_back(s.radius);
  }
  if (r.mass) {
    const core::TemplateMassProperties& m = *r.mass;
    t.has_mass_properties = true;
    t.mass_density = m.density;
    t.mass.mass = m.mass;
    t.mass.volume = m.volume;
    t.mass.center_of_mass = {m.center_of_mass[0], m.center_of_mass[1], m.center_of_mass[2]};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t.mass.inertia[a * 3 + b] = m.inertia[a][b];
  }
  return t;
}

dem::BodyTemplate read_body_template(const std::filesystem::path& file) {
  return to_body_template(core::read_template_json(file));
}

dem::BodyTemplate scaled_template(const dem::BodyTemplate& t, double s) {
  if (!(s > 0.0)) throw std::invalid_argument("template scale must be > 0");
  dem::BodyTemplate o = t;
  for (dem::Vec3& c : o.centers) c *= s;
  for (double& r : o.radii) r *= s;
  if (o.has_mass_properties) {
    o.mass.volume *= s * s * s;
    o.mass.mass *= s * s * s;
    o.mass.center_of_mass *= s;
    for (double& v : o.mass.inertia) v *= s * s * s * s * s;
  }
  return o;
}

dem::Vec3 template_half_extents(const dem::BodyTemplate& t) {
  dem::Vec3 e;
  for (std::size_t s = 0; s < t.radii.size(); ++s) {
    e.x = std::max(e.x, std::abs(t.centers[s].x) + t.radii[s]);
    e.y = std::max(e.y, std::abs(t.centers[s].y) + t.radii[s]);
    e.z = std::max(e.z, std::abs(t.centers[s].z) + t.radii[s]);
  }
  return e;
}

double template_bounding_radius(const dem::BodyTemplate& t) {
  double r = 0;
  for (std::size_t s = 0; s < t.radii.size(); ++s)
    r = std::max(r, dem::norm(t.centers[s]) + t.radii[s]);
  return r;
}

}  // namespace pipelines

#include "pipelines/common/body_template.hpp"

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

}  // namespace pipelines

#pragma once
/// \file The one place a clump template (core's record, from a template JSON file or from
/// clump/) becomes the DEM's dem::BodyTemplate. dem/ knows nothing of core/ or clump/; this
/// adapter is the only bridge.

#include <filesystem>

#include "core/clump_template.hpp"
#include "dem/system.hpp"

namespace pipelines {

/// The DEM's template of a record: sphere centres and radii [m]; the source surface's mass
/// properties (mass, volume, centre of mass, inertia) with their density when the record has
/// them, else none (the DEM integrates the sphere union).
dem::BodyTemplate to_body_template(const core::ClumpTemplateRecord& record);

/// Reads a template JSON file (docs/scenario.md) into a dem::BodyTemplate.
/// \throws std::invalid_argument / std::runtime_error naming the file and the field.
dem::BodyTemplate read_body_template(const std::filesystem::path& file);

/// Scales a template (centres, radii and, when present, mass properties) by s [-] > 0:
/// lengths by s, volume and mass by s^3, inertia by s^5.
/// \throws std::invalid_argument unless s > 0.
dem::BodyTemplate scaled_template(const dem::BodyTemplate& t, double s);

/// Axis-aligned half-extents of a template's spheres about its origin [m] (x, y, z).
dem::Vec3 template_half_extents(const dem::BodyTemplate& t);
/// Largest distance from the template origin to a sphere surface [m].
double template_bounding_radius(const dem::BodyTemplate& t);

}  // namespace pipelines

#pragma once
/// \file The clump-template record (spheres in the body frame [m], the source surface's mass
/// properties, the fill's metrics and where the template came from) with the one writer and
/// reader of its JSON file ("gangue-clump-template", version 1; docs/scenario.md, "Clump
/// template JSON"). clump/ builds templates and writes them through template_to_json; the DEM
/// side (pipelines) reads them through read_template_json and adapts the record to
/// dem::BodyTemplate in one place.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace core {

using Vec3d = std::array<double, 3>;
/// Row-major 3 x 3: m[row][column].
using Mat3d = std::array<Vec3d, 3>;
inline constexpr Mat3d kIdentity3 = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

struct TemplateSphere {
  Vec3d center{};     ///< body frame [m]
  double radius = 0;  ///< [m], > 0
};

/// Mass properties of the source surface (exact, not the sphere union's), body frame.
struct TemplateMassProperties {
  double density = 0;                 ///< [kg/m^3]
  double volume = 0;                  ///< [m^3]
  double mass = 0;                    ///< [kg]
  Vec3d center_of_mass{};             ///< [m]
  Mat3d inertia{};                    ///< about the centre of mass, body axes [kg m^2]
  Vec3d principal_moments{};          ///< ascending [kg m^2] (0 if the file gave none)
  Mat3d principal_axes = kIdentity3;  ///< columns = principal axes [-]
};

/// Quality of the clump against its surface (clump/metrics.hpp has the definitions).
struct TemplateMetrics {
  int n_spheres = 0;
  double r_min_m = 0, r_max_m = 0, d_eq_m = 0;                                  ///< [m]
  double volume_ratio = 0, iou = 0, spill = 0, uncovered = 0, voxel_error = 0;  ///< [-]
  int voxel_resolution = 0;
  double mean_dev_mesh_to_clump = 0, max_dev_mesh_to_clump = 0, mean_dev_clump_to_mesh = 0,
         max_dev_clump_to_mesh = 0, hausdorff = 0;                        ///< divided by d_eq [-]
  double inertia_error_same_density = 0, inertia_error_mass_matched = 0;  ///< [-]
  double sphericity_mesh = 0, sphericity_clump = 0;                       ///< [-]
};

/// The fill's own grid estimates.
struct TemplateFill {
  int grid_resolution = 0;
  int candidates = 0;
  double grid_iou = 0, grid_spill = 0, grid_uncovered = 0;  ///< [-]
  double build_seconds = 0;                                 ///< [s]
};

/// Where a template came from.
struct TemplateSource {
  std::string kind;             ///< "mesh", "parametric", "outline", ...
  std::string file;             ///< source mesh or library file ("" if none)
  std::string mesh_unit = "m";  ///< length unit of the source coordinates
  double unit_to_m = 1.0;       ///< metres per source unit
  std::string shape_class;      ///< class name, if any
  Vec3d dimensions_m{};         ///< L, I, S of the source [m]
  int n_faces = 0;              ///< faces of the source surface
  Mat3d rotation = kIdentity3;  ///< x_body = rotation * (x_source * unit_to_m - origin_m)
  Vec3d origin_m{};             ///< [m]
  /// Written only when set: the photograph, the particle's id in it and the Fourier
  /// harmonics of its outline, for templates made from a measured outline.
  std::string photo;
  int particle_id = -1;
  int harmonics = 0;
};

/// One clump template as its file holds it; SI units.
struct ClumpTemplateRecord {
  std::string name;
  std::vector<TemplateSphere> spheres;
  std::optional<TemplateMassProperties> mass;  ///< absent: the DEM integrates the union
  std::optional<TemplateMetrics> metrics;
  std::optional<TemplateFill> fill;
  std::optional<TemplateSource> source;
};

/// {"format": "gangue-clump-template", "version": 1, "name", "length_unit": "m", "spheres",
///  "mass_properties", "metrics", "fill", "source"} (absent optionals are left out), doubles
/// with 17 significant digits, 2-space indent. Byte-stable.
std::string template_to_json(const ClumpTemplateRecord& t);

/// Parses a template: the writer's output or a hand-written file with at least "spheres"
/// ([{"center": [x, y, z], "radius": r}, ...]); "length_unit" (default "m", any length of
/// core/units.hpp) scales lengths to metres; "name" defaults to `default_name`.
/// \throws std::invalid_argument naming `where` and the field.
ClumpTemplateRecord template_from_json(const std::string& text, std::string_view where,
                                       const std::string& default_name = "clump");
/// Reads a template file (the name defaults to the file's stem).
/// \throws std::runtime_error (unreadable) or std::invalid_argument, naming the file.
ClumpTemplateRecord read_template_json(const std::filesystem::path& file);

}  // namespace core

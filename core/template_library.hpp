#pragma once
/// \file The template library (`templates.json`, written by `gangue clump --library`, read by
/// `gangue compress` through `shapes.templates`): per sieve class × shape class the measured
/// count and ratio, the cell's mean proportions, and its clump templates with weights, source
/// and metrics. Template files are named relative to templates.json.

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/shape_class.hpp"

namespace core {

/// One template of a cell.
struct TemplateEntry {
  std::string file;      ///< template JSON, relative to templates.json
  double weight = 1;     ///< drawing weight within the cell [-], > 0
  std::string kind;      ///< source kind: "outline", "parametric" or "mesh"
  std::string photo;     ///< source photograph ("" if none)
  int particle_id = -1;  ///< particle id in the photograph (-1 if none)
  int harmonics = 0;     ///< Fourier harmonics of the outline (0 if none)
  int n_spheres = 0;     ///< spheres of the template
  double iou = 0;        ///< IoU of the clump with its surface [-] (fill grid or metrics)
};

/// One sieve class × shape class cell.
struct TemplateCell {
  std::string size_class;                   ///< library label, e.g. "10-20 mm" or "unscaled"
  double sieve_lo_mm = 0, sieve_hi_mm = 0;  ///< its range [mm]; both 0 if unscaled
  ShapeClass shape = ShapeClass::kEllipsoid;
  int count = 0;                      ///< particles measured in the cell
  double fraction_of_size_class = 0;  ///< count / particles of the sieve class [-]
  double elongation = 0;              ///< mean L/I of the cell's template surfaces [-], >= 1
  double flatness = 0;                ///< mean S/I [-], in (0, 1]
  std::vector<TemplateEntry> templates;
};

/// The whole file.
struct TemplateLibrary {
  std::string library;  ///< the library.json it was made from
  /// Measured number fractions over all particles, ShapeClass order [-] (the totals).
  std::array<double, kNumShapeClasses> shape_ratio{};
  std::vector<TemplateCell> cells;
};

/// templates.json text (schema "gangue.clump.templates/1", 2-space indent).
std::string template_library_to_json(const TemplateLibrary& t);
/// Parses it. \throws std::invalid_argument naming `where` and the field.
TemplateLibrary template_library_from_json(const std::string& text, std::string_view where);
/// Reads a templates.json. \throws std::runtime_error (unreadable) / std::invalid_argument.
TemplateLibrary read_template_library(const std::filesystem::path& file);

}  // namespace core

#pragma once
/// \file The particle factory: a graded, shape-mixed set of clumps of a target mass, placed
/// without overlap in a vertical cylinder (docs/compress.md, "particles").
///
/// Sizes: each particle's intermediate dimension I is its sieve size d (I is what passes a
/// square aperture). Within a sieve class [lo, hi] d is drawn by number with the density
/// that makes the class's mass follow the Talbol curve, p(d) ~ d^(n-4) (mass ~ d^3 times the
/// mass density dP/dd ~ d^(n-1)). Sizes are resolved only down to the cut-off: the class
/// containing it is drawn on [cutoff, upper]. `kKeepFraction` gives that class the mass of
/// everything below its upper sieve (the fines and any class wholly below the cut-off), so
/// every coarser class keeps its Table 1 fraction; `kDrop` leaves the mass below the cut-off
/// out (the sample is lighter than the target); `kRenormalize` keeps the target mass and
/// shares the mass below the cut-off among all resolved classes in proportion to their own
/// (the resolved part of the curve, P'(d) = (P(d) - P(c)) / (100 - P(c)), scaled to 100 %).

///
/// Shapes: each sieve class takes its own shape ratio by number and, within a (sieve class,
/// shape class) cell, one of the cell's templates drawn by weight, scaled so that its
/// intermediate dimension I equals the drawn sieve size. Where a library measured the
/// cells (`measured`, from a `gangue clump` templates.json), a cell without a measurement
/// falls back, in this order (listed in ParticleSet::cells and summary.json `sample.cells`):
/// 1. a sieve class with no measured counterpart takes the library's total ratio and, per
///    shape, the templates of the same shape in the nearest measured sieve class;
/// 2. a shape without any measured template: clump/'s parametric surface of the class with
///    the class's measured mean proportions (over the library), else its default ones.
/// Without a library, every sieve class takes `shape_ratio` and each class's parametric
/// surface (core::default_proportions, or `shapes`), filled with spheres by clump/.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/clump_template.hpp"
#include "core/shape_class.hpp"
#include "dem/system.hpp"
#include "pipelines/compress/grading.hpp"

namespace pipelines {

/// What happens to the mass finer than the cut-off.
enum class FinesPolicy { kKeepFraction, kDrop, kRenormalize };

/// One shape class without a measured template: its proportions, or a template file.
struct ShapeSpec {
  double elongation = 1.5;  ///< L / I [-], >= 1
  double flatness = 0.7;    ///< S / I [-], in (0, 1]
  /// A clump template (e.g. from `gangue clump`) used instead of the parametric surface.
  std::optional<core::ClumpTemplateRecord> file_template;
};

/// The classes' default proportions, core::default_proportions.
std::array<ShapeSpec, core::kNumShapeClasses> default_shapes();

/// How clump/ fills the parametric surfaces of the factory.
struct TemplateFillSpec {
  /// Spheres per template [-], >= 1: the CI-scale budget; the 2 kg samples take 25 (the
  /// sphere-budget study of docs/compress.md).
  /// With `accuracy`, the most a template may take.
  int n_spheres = 12;
  /// Target IoU of each template with its surface, in (0, 1): the fewest spheres (up to
  /// n_spheres) reaching it (clump::FillOptions::target_iou); 0 = n_spheres each.
  double accuracy = 0;
  /// No sphere smaller than this times the largest [-], in (0, 1]: a small sphere sets the
  /// time step (the Rayleigh time scales with the radius).
  double min_radius_ratio = 0.4;
  int prism_sides = 3;    ///< sides of the prism's section (clump::ParametricOptions)
  double rounding = 0.2;  ///< edge rounding, fraction of S/2 (clump::ParametricOptions)
  /// Folder of filled templates kept between runs (template JSON named by a hash of
  /// everything that makes them); empty: fill in memory every run.
  std::filesystem::path cache_dir;
};

/// A template a cell can draw.
struct TemplateChoice {
  std::string name;                  ///< for the summary (file stem or class name)
  core::ClumpTemplateRecord record;  ///< any size: scaled so that its I is the sieve size
  double weight = 1;                 ///< within the cell [-], > 0
};

/// One measured sieve class of a template library.
struct MeasuredSieve {
  std::string label;      ///< "10-20 mm", "unscaled"
  double lo = 0, hi = 0;  ///< [m]; both 0: unscaled (holds for every size)
  std::array<double, core::kNumShapeClasses> ratio{};  ///< counts by number [-]
  std::array<std::vector<TemplateChoice>, core::kNumShapeClasses> templates;
};

struct FactorySpec {
  double target_mass = 2.0;  ///< [kg], > 0
  Grading grading;           ///< n, D, sieves
  double cutoff = 0.005;     ///< smallest resolved sieve size [m], in (0, D)
  FinesPolicy fines = FinesPolicy::kKeepFraction;
  /// Shape mix by number, ShapeClass order [-], >= 0, not all zero (default: the study's);
  /// with `measured`, the library's totals (used by sieve classes it did not measure).
  std::array<double, core::kNumShapeClasses> shape_ratio{3.0, 1.2, 2.3, 1.5, 2.0};
  std::array<ShapeSpec, core::kNumShapeClasses> shapes = default_shapes();
  /// Measured mean proportions per class (fallback surface), if the library had the class.
  std::array<std::optional<core::ShapeProportions>, core::kNumShapeClasses> measured_proportions;
  std::vector<MeasuredSieve> measured;  ///< empty: no library
  TemplateFillSpec fill;
  double density = 2700.0;  ///< particle material density [kg/m^3], > 0
  /// Particles of a sieve size below this are single spheres of the volume their drawn
  /// shape has at that size (the fines' coarse-graining in shape, docs/compress.md); their
  /// shape class is drawn and counted as for any particle [m], >= 0 (0: none).
  double sphere_below = 0.0;
};

/// \throws std::invalid_argument naming the field and its value.
void validate(const FactorySpec& s);

/// One generated particle.
struct Particle {
  int sieve_class = 0;  ///< index into the grading classes
  core::ShapeClass shape = core::ShapeClass::kEllipsoid;
  double size = 0;    ///< sieve size = intermediate dimension I [m]
  double length = 0;  ///< longest dimension L [m] (of the template's surface)
  double mass = 0;    ///< [kg]
  double volume = 0;  ///< solid volume [m^3]
  int tmpl = 0;       ///< index into ParticleSet::templates
  int cell = 0;       ///< index into ParticleSet::cells
};

/// Per sieve class: target and achieved mass.
struct ClassStats {
  double lower = 0, upper = 0;       ///< resolved size range [m]
  double target_mass = 0, mass = 0;  ///< [kg]
  double table_percent = 0;          ///< Talbol class fraction [%]
  int count = 0;
};

/// Per (sieve class, shape class) with a ratio > 0: what was drawn and from where.
struct CellStats {
  int sieve_class = 0;
  double lower = 0, upper = 0;  ///< resolved size range [m]
  core::ShapeClass shape = core::ShapeClass::kEllipsoid;
  double target_ratio = 0;  ///< share by number within the sieve class [-]
  int count = 0;
  double mass = 0;                                     ///< [kg]
  std::vector<std::pair<std::string, int>> templates;  ///< name, particles drawn
  std::string source;    ///< "measured", "parametric" (no library) or "file"
  std::string fallback;  ///< "" or which fallback of the file comment was taken, and why
};

struct ParticleSet {
  std::vector<dem::BodyTemplate> templates;  ///< one per particle, with mass properties
  std::vector<Particle> particles;
  std::vector<ClassStats> classes;
  std::vector<CellStats> cells;
  std::array<int, core::kNumShapeClasses> shape_count{};
  double mass = 0, volume = 0;  ///< totals [kg], [m^3]
  long n_spheres = 0;
  int n_sphere_particles = 0;  ///< particles drawn as single spheres (FactorySpec::sphere_below)
  double largest_length = 0;   ///< largest L [m]
};

/// A template ready to be scaled: I = 1 m, mass properties at `density`.
struct UnitTemplate {
  dem::BodyTemplate tmpl;
  double length = 1;  ///< L at I = 1 m [m]
};
/// Scales a record so that its intermediate dimension is 1 m: the source surface's I
/// (source.dimensions_LIS_m) when recorded, else the spheres' intermediate bounding-box
/// extent; mass properties of the surface rescaled to `density`, or the sphere union's.
UnitTemplate unit_template(const core::ClumpTemplateRecord& record, double density);

/// One sphere of the given volume [m^3] and mass [kg], centred on its centre of mass.
dem::BodyTemplate sphere_template(double volume, double mass);

/// The filled parametric template of class c with L/I = elongation, S/I = flatness (I = 1 m),
/// from fill.cache_dir when it holds it (bit-identical to a fresh fill), else filled by
/// clump/ and stored there.
core::ClumpTemplateRecord parametric_record(core::ShapeClass c, double elongation, double flatness,
                                            const TemplateFillSpec& fill, double density);

/// Draws the particles (seeded, reproducible for a given seed and spec).
/// \throws std::invalid_argument (validate).
ParticleSet make_particles(const FactorySpec& spec, std::uint64_t seed);

/// Placement of a particle: template-frame origin and orientation.
struct Placement {
  dem::Vec3 position;
  dem::Quat orientation;
};

/// Places the particles without overlap in the cylinder of radius `radius` [m] about the
/// z axis between z = 0 and z = height [m], in random order with random orientations. Each
/// particle takes the lowest of several valid random positions, so the cloud fills from
/// the floor up at a random-packing density (short fall, fast deposition).
/// \throws std::runtime_error if a particle cannot be placed (the message suggests a taller
/// fill height).
std::vector<Placement> place_particles(const ParticleSet& set, double radius, double height,
                                       std::uint64_t seed);

}  // namespace pipelines

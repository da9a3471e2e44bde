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
/// out (the sample is lighter than the target).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/compress/grading.hpp"
#include "pipelines/compress/shape_templates.hpp"

namespace pipelines {

/// What happens to the mass finer than the cut-off.
enum class FinesPolicy { kKeepFraction, kDrop };

/// One shape class: its proportions, or a template file standing in for it.
struct ShapeSpec {
  double elongation = 1.5;  ///< L / I [-], >= 1
  double flatness = 0.7;    ///< S / I [-], in (0, 1]
  /// A clump template (e.g. from `gangue clump`) used instead of the parametric one; it is
  /// scaled so that its intermediate bounding-box dimension equals the sieve size.
  std::optional<dem::BodyTemplate> file_template;
};

/// Default proportions of the five classes (L/I, S/I), chosen for the source study's classes:
/// ellipsoid 1.4/0.8, cone 1.6/0.8, sheet 1.6/0.5, prism 1.5/0.7, cylinder 1.8/0.9.
std::array<ShapeSpec, kShapeClasses> default_shapes();

struct FactorySpec {
  double target_mass = 2.0;  ///< [kg], > 0
  Grading grading;           ///< n, D, sieves
  double cutoff = 0.005;     ///< smallest resolved sieve size [m], in (0, D)
  FinesPolicy fines = FinesPolicy::kKeepFraction;
  /// Shape mix by number: ellipsoid, cone, sheet, prism, cylinder [-], >= 0, not all zero.
  std::array<double, kShapeClasses> shape_ratio{3.0, 1.2, 2.3, 1.5, 2.0};
  std::array<ShapeSpec, kShapeClasses> shapes = default_shapes();
  TemplateResolution resolution;
  double density = 2700.0;  ///< particle material density [kg/m^3], > 0
};

/// \throws std::invalid_argument naming the field and its value.
void validate(const FactorySpec& s);

/// One generated particle.
struct Particle {
  int sieve_class = 0;  ///< index into the grading classes
  ShapeClass shape = ShapeClass::kEllipsoid;
  double size = 0;    ///< sieve size = intermediate dimension I [m]
  double length = 0;  ///< longest dimension L [m] (bounding box of the template)
  double mass = 0;    ///< [kg]
  double volume = 0;  ///< solid volume (sphere union) [m^3]
  int tmpl = 0;       ///< index into ParticleSet::templates
};

/// Per sieve class: target and achieved mass.
struct ClassStats {
  double lower = 0, upper = 0;       ///< resolved size range [m]
  double target_mass = 0, mass = 0;  ///< [kg]
  double table_percent = 0;          ///< Talbol class fraction [%]
  int count = 0;
};

struct ParticleSet {
  std::vector<dem::BodyTemplate> templates;  ///< one per particle, with mass properties
  std::vector<Particle> particles;
  std::vector<ClassStats> classes;
  std::array<int, kShapeClasses> shape_count{};
  double mass = 0, volume = 0;  ///< totals [kg], [m^3]
  long n_spheres = 0;
  double largest_length = 0;  ///< largest L [m]
};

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

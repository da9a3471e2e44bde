#pragma once
/// \file Deterministic synthetic ground truth: silhouettes of the five shape classes in random
/// sizes, orientations, colours and lighting, with sensor noise, cast shadows and touching
/// pairs, rendered into photographs with exact labels.
///
/// Each class is a resting 3D body with dimensions L >= I >= S, drawn as its plan view (from
/// above) and, in "row" scenes, its side view (camera horizontal, particles laid in a row):
/// * ellipsoid: plan ellipse (I/L 0.55-0.95) with small harmonic bumps; side ellipse, S/I
/// 0.65-0.95;
/// * cone (lying on its side): plan triangle with slightly rounded corners (I/L 0.55-1); side
///   triangle, S/I 0.6-1;
/// * prism: plan near-rectangle (I/L 0.62-0.95), sharp corners; side rectangle, S/I 0.6-1;
/// * cylinder (lying): plan rectangle with rounded corners (I/L 0.25-0.42); side rectangle,
///   S/I 0.88-1;
/// * sheet: plan rounded convex polygon or ellipse (I/L 0.5-0.95); side thin rectangle,
///   S/I 0.12-0.38.
/// All randomness comes from SplitMix64 seeded by (seed, scene), so a scene is the same on every
/// platform and does not depend on which other scenes are made.

#include <cstdint>
#include <string>
#include <vector>

#include "shape/classify.hpp"
#include "shape/contour.hpp"
#include "shape/image.hpp"

namespace shape {

/// Settings of the synthetic set.
struct SyntheticSettings {
  std::uint64_t seed = 20240611;
  int n_scatter_scenes = 25;       ///< scenes with randomly scattered particles
  int particles_per_scatter = 20;  ///< per scatter scene (some fewer if placement fails)
  int scatter_width_px = 900, scatter_height_px = 700;  ///< [px]
  int n_row_scenes = 64;  ///< scenes with a plan and a side view of a row
  int particles_per_row = 8;
  double min_length_px = 32, max_length_px = 120;  ///< range of L [px]
  double noise_sigma = 5.0;                        ///< Gaussian sensor noise [grey levels]
  double lighting_gradient = 0.25;  ///< relative brightness change across the photo [-]
  double shadow_strength = 0.12;    ///< darkening of a light background by cast shadows [-]
  double touching_fraction = 0.3;   ///< share of scatter particles placed touching another [-]
  double mm_per_px = 0.25;          ///< scale the labels state [mm/px]
};

/// One rendered particle and its truth.
struct SyntheticParticle {
  int label = 0;  ///< value in the scene's label image
  ShapeClass shape = ShapeClass::kEllipsoid;
  Outline plan_px;          ///< exact plan outline in the plan image [px]
  Outline side_px;          ///< exact side outline in the side image [px] (row scenes only)
  double length_px = 0;     ///< L of plan_px (as ShapeIndices::length) [px]
  double width_px = 0;      ///< I of plan_px: minimum Feret width [px]
  double thickness_px = 0;  ///< S [px]
  double area_px = 0;       ///< exact plan area [px^2]
  int touching = 0;         ///< label of the particle it touches, 0 if none
};

/// One scene: a plan photo, for row scenes a side photo, and the truth.
struct SyntheticScene {
  std::string name;  ///< "scatter_007" or "row_012"
  bool is_row = false;
  bool dark_background = false;
  Image plan;
  Image side;              ///< empty for scatter scenes
  LabelImage plan_labels;  ///< particle label per pixel (pixel centre inside the outline)
  std::vector<SyntheticParticle> particles;
};

/// Number of scenes the settings describe (scatter first, then rows).
int n_synthetic_scenes(const SyntheticSettings& s);
/// Renders scene `index` in [0, n_synthetic_scenes). \throws std::invalid_argument otherwise.
SyntheticScene make_synthetic_scene(const SyntheticSettings& s, int index);
/// Label file: one row per particle (scene, label, class, L, I, S, area, equivalent diameter
/// in px and mm, touching).
std::string synthetic_labels_csv(const std::vector<SyntheticScene>& scenes, double mm_per_px);

/// A photo of a ruler among grains, for find_ruler(): a light ruler body with dark ticks
/// every period_px along one long edge (every 5th longer, every 10th longer still, as a mm
/// rule), on a darker textured background with grains (ellipses) around it, rendered with
/// 4 x 4 supersampling, Gaussian blur and sensor noise; no perspective.
struct RulerSceneSettings {
  std::uint64_t seed = 20261219;
  int width_px = 900, height_px = 700;  ///< [px]
  double period_px = 8;                 ///< tick spacing [px]
  int n_ticks = 70;                     ///< graduations drawn
  double ruler_width_px = 70;           ///< across the ruler [px]
  double angle_deg = 0;                 ///< ruler axis from the image x axis (y down) [deg]
  double tick_width_px = 1.4;           ///< [px]
  double blur_sigma_px = 1.0;           ///< [px]
  double noise_sigma = 6;               ///< [grey levels]
  int n_grains = 12;                    ///< ellipses placed clear of the ruler
  bool draw_ruler = true;               ///< false: the same photo without the ruler
};

/// The rendered photo and its truth.
struct RulerScene {
  Image photo;                  ///< BGR
  Outline ruler_px;             ///< the ruler body (4 corners) [px]
  std::vector<Outline> grains;  ///< the grains' outlines [px]
};

/// \throws std::invalid_argument when the ruler does not fit in the photo.
RulerScene make_ruler_scene(const RulerSceneSettings& s);

}  // namespace shape

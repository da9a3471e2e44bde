#pragma once
/// \file Segmentation of particle photographs: particles on a plain background (light, dark or
/// coloured, possibly unevenly lit, possibly a board smaller than the photo) -> one sub-pixel
/// outline per particle.
///
/// Steps (all in pixels): (1) background colour = the dominant colour (mode of a coarse colour
/// histogram); (2) colour distance to it (CIE L*a*b* on white, grey or black; on a coloured
/// board the deficit of the board's own hue, see ColourSpace), with the background re-fitted
/// as a quadratic surface in (x, y) to flatten uneven lighting, from open background only (not
/// the penumbra next to particles); (3) Otsu (1979) or adaptive threshold of the
/// distance; (4) the support = largest background region; if its convex hull is smaller than
/// the photo (a board) only the hull, eroded by a rim, is kept; (5) opening, hole filling;
/// (6) touching particles split by marker flooding of the distance transform (watershed,
/// Beucher & Meyer 1993) from its local maxima, pieces re-merged when the neck between them is
/// wide (saddle / smaller peak > split_neck_ratio); (7) pieces touching the photo border or the
/// board rim, and specks below min_area_px, removed; (8) each outline traced at the threshold
/// by marching squares on the distance field (sub-pixel) and smoothed along its arc.

#include <array>
#include <string>
#include <vector>

#include "shape/contour.hpp"
#include "shape/image.hpp"

namespace shape {

/// How the colour-distance image is thresholded.
enum class ThresholdMethod {
  kOtsu,      ///< one global threshold (Otsu 1979), after lighting flattening
  kAdaptive,  ///< local mean threshold over adaptive_block_px windows (strong shadows)
};

/// Colour space of the distance to the background colour.
enum class ColourSpace {
  kRgb,  ///< encoded R, G, B scaled to 0..100 (opponent axes): linear in the covered fraction
  kLab,  ///< CIE L*a*b*: perceptual, but nonlinear across an edge
  /// How much of the background's own hue a pixel lacks: its chroma (colour minus its grey
  /// part, encoded RGB 0..100) projected on the background's chroma direction, subtracted
  /// from the background's. For a coloured board (the red board's "redness"): linear across an
  /// edge, blind to the particles' lightness and own tint, and a shadow on the board only
  /// scales it by the shading.
  kBackgroundHue,
  /// kBackgroundHue when the dominant colour is saturated (chroma >= kSaturatedBackground),
  /// else kLab (white, grey or black backgrounds, where lightness carries the contrast).
  kAuto,
};

/// Chroma of the dominant colour (encoded RGB scaled to 0..100) from which kAuto treats the
/// background as a coloured board [-].
inline constexpr double kSaturatedBackground = 15.0;

/// Settings of segment(); validate() checks them.
struct SegmentSettings {
  ThresholdMethod threshold = ThresholdMethod::kOtsu;
  ColourSpace colour_space = ColourSpace::kAuto;
  int adaptive_block_px = 101;      ///< window of the adaptive threshold [px], odd, >= 3
  double adaptive_offset = -5.0;    ///< added to the local mean (colour-distance units)
  double lightness_weight = 1.0;    ///< weight of lightness against chroma (kLab, kRgb) [-], > 0
  bool flatten_lighting = true;     ///< fit the background as a quadratic surface
  int background_margin_px = 30;    ///< the fit ignores pixels this close to a particle [px]
  int opening_radius_px = 2;        ///< morphological opening radius [px], >= 0
  double min_area_px = 150.0;       ///< specks below this area are removed [px^2]
  bool remove_border = true;        ///< remove particles touching the photo border / board rim
  int support_rim_px = 6;           ///< erosion of a board's hull before the rim test [px]
  bool split_touching = true;       ///< watershed split of touching particles
  double split_neck_ratio = 0.65;   ///< merge pieces whose saddle/peak distance exceeds it [-]
  double smoothing_sigma_px = 0.7;  ///< Gaussian smoothing of the outline along its arc [px]
};

/// \throws std::invalid_argument naming the field and its value.
void validate(const SegmentSettings& s);

/// Settings for side views: thin particles (sheets seen edge-on) are only a few pixels high,
/// so the opening is 1 px and specks are 40 px^2.
SegmentSettings side_view_settings(SegmentSettings plan);

/// One particle found in a photograph.
struct DetectedParticle {
  int id = 0;                         ///< 1-based, stable for a given photo and settings
  Outline outline_px;                 ///< sub-pixel outline in image coordinates [px]
  double area_px = 0;                 ///< area enclosed by outline_px [px^2]
  int pixel_count = 0;                ///< pixels of its mask [px^2]
  Eigen::Vector2d centroid_px{0, 0};  ///< area centroid of outline_px [px]
  double inscribed_radius_px = 0;     ///< largest inscribed circle, from the mask [px]
  bool was_split = false;             ///< separated from a touching neighbour by the watershed
};

/// What segment() found and why the others were dropped.
struct Segmentation {
  std::vector<DetectedParticle> particles;
  LabelImage labels;  ///< final mask: particle id per pixel, 0 elsewhere
  std::array<double, 3> background_lab{0, 0, 0};  ///< dominant colour, CIE L*a*b*
  ColourSpace colour_space = ColourSpace::kLab;   ///< the one used (kAuto resolved)
  double threshold = 0;                           ///< on the colour distance [its units]
  bool board_found = false;                       ///< the support is a board smaller than the photo
  int n_removed_border = 0;                       ///< pieces dropped for touching the border or rim
  int n_removed_small = 0;                        ///< pieces dropped below min_area_px
  int n_split = 0;                                ///< extra particles created by splitting
  int n_merged = 0;  ///< segment_packed(): merges of grains across a weak border
  /// segment() only: share of the support above the threshold (after opening) [-]
  double foreground_fraction = 0;
  /// segment() only: share of the support that is open background, farther than
  /// kOpenBackgroundReach x the photo's short side from the foreground [-]
  double open_background_fraction = 0;
  /// segment() only: median colour distance of the background over the threshold [-]
  double background_spread = 0;
  /// segment() only: mean grey-level gradient of the open background over that of the whole
  /// support [-] (1 when there is no open background)
  double background_texture = 1;
};

/// Reach of "open" background for Segmentation::open_background_fraction, as a fraction of the
/// photo's short side [-].
inline constexpr double kOpenBackgroundReach = 0.02;

/// Segments a photograph. \throws std::invalid_argument for an empty image or bad settings.
Segmentation segment(const Image& image, const SegmentSettings& settings = {});

/// Settings of segment_packed(); validate() checks them.
struct PackedBedSettings {
  /// Pixel classifier: text of train_grain_classifier() (shape/grain_classifier.hpp);
  /// empty = the built-in model.
  std::string model;
  double marker_probability = 0.4;  ///< seeds: P(interior) above this [-], in (0, 1)
  double marker_erosion_px = 0;     ///< seeds are eroded by this radius [px], >= 0
  double split_h_px = 6.0;  ///< a seed splits at necks: distance maxima standing this high [px]
  /// a pixel joins a grain when P(interior) + edge_weight P(edge) - P(matrix) >= grain_margin
  double grain_margin = 0.0;
  double edge_weight = 0.0;  ///< [-], in [0, 1]
  int grow_px = 1;           ///< rings of unclaimed pixels each grain takes after the flooding [px]
  /// adjacent grains merge while the mean P(edge) along their shared border is below this
  /// [-], in [0, 1]; 0 = never
  double merge_edge_below = 0.5;
  /// ... and only when the union's solidity (area over convex-hull area) is at least this [-]
  double merge_min_solidity = 0.8;
  /// ... and their shared border is at least this times the smaller one's equivalent diameter
  /// long [-] (a grain cut in two shares a border across it; touching grains a short contact)
  double merge_min_contact = 1.0;
  double min_mean_interior = 0.38;  ///< a grain's mean P(interior) is at least this [-]
  /// ... and its mean P(edge) along its rim (each rim pixel's largest of itself and its
  /// outward neighbours) at least this [-]: a grain is outlined, a sand patch is not; 0 = off
  double min_rim_edge = 0.25;
  double min_area_px = 30.0;        ///< smaller grains are removed [px^2]
  bool remove_border = true;        ///< remove grains touching the photo border
  double smoothing_sigma_px = 0.7;  ///< Gaussian smoothing of the outline along its arc [px]
};

/// \throws std::invalid_argument naming the field and its value.
void validate(const PackedBedSettings& s);

/// Segments a photograph of a packed bed (grains touching each other and a sandy matrix, no
/// plain background). (1) Every pixel is classified grain interior / grain edge / matrix by a
/// random forest on multi-scale features (classify_pixels(), trained on hand-masked gravel
/// tiles); (2) seeds = pixels with P(interior) > marker_probability, eroded, each seed split
/// at its necks by the h-maxima (height split_h_px) of its distance transform; (3) seeds
/// grow by marker-controlled flooding (Beucher & Meyer 1993) in order of rising P(edge),
/// through pixels where P(interior) - P(matrix) >= grain_margin, so grains stop at the
/// matrix and meet each other along the edge class's ridge; (4) adjacent grains merge, weakest
/// border first, while the mean P(edge) along their shared border is below merge_edge_below,
/// the union's solidity at least merge_min_solidity and the border at least merge_min_contact
/// x the smaller one's d_eq long (a grain cut at a neck or a dark streak); (5) grains with mean
/// P(interior) < min_mean_interior, mean P(edge) along their rim < min_rim_edge (shadows, sand
/// patches: not outlined) or below min_area_px are dropped. Outlines by marching squares on
/// each grain's mask. On the held-out imagegrains tiles 6 and 7, grains >= 20 px, IoU >= 0.5,
/// rulers removed as `gangue shape --ruler 1` does: precision 0.84, recall 0.77, d_eq median
/// +0.3 %, count -6.2 % and -9.7 % (bench/shape_eval; shape/README.md).
/// \throws std::invalid_argument for an empty image, bad settings or an unreadable model.
Segmentation segment_packed(const Image& image, const PackedBedSettings& settings = {});

/// How particles_from_labels() traces outlines.
enum class OutlineMethod {
  kPixelCentres,  ///< OpenCV's 8-connected contour through boundary pixel centres (as the
                  ///< reference tables of ../shared/data/photos/reference use)
  kSubpixel,      ///< marching squares at 0.5 on the binary mask (about the pixel-count area)
};

/// Particles of a given label image (e.g. hand-made masks). Labels touching nothing are kept;
/// labels with fewer than min_pixels pixels are skipped. Each outline is traced on the label's
/// own crop padded by 2 zero pixels, so neighbours never merge.
std::vector<DetectedParticle> particles_from_labels(const LabelImage& labels, OutlineMethod method,
                                                    int min_pixels = 1);

}  // namespace shape

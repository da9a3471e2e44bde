#pragma once
/// \file Per-pixel classes of a packed-bed photo -- grain interior, grain edge, matrix (sand,
/// shadow, gaps) -- from a random forest (Breiman 2001, OpenCV's ml::RTrees) on multi-scale
/// features, as ilastik's pixel classifier does (Berg et al. 2019, Nat. Methods 16).
///
/// Features (kNumPixelFeatures per pixel, on CIE L*a*b* with L in 0..100): Gaussian-smoothed
/// L, a, b at sigma 1 and 4 px; at sigma 1, 2, 4 and 8 px the scale-normalised gradient
/// magnitude sigma |grad L|, Laplacian of Gaussian sigma^2 (Lxx + Lyy) and both Hessian
/// eigenvalues sigma^2 lambda (Lindeberg 1998); the local standard deviation of L at sigma 2, 4
/// and 8 px (texture); and L minus its sigma-16 mean (a shadow is darker than its
/// surroundings). Training labels come from instance masks: edge = pixels within 1 px of a
/// change of label (either side), interior = other grain pixels, matrix = other label-0 pixels.

#include <cstdint>
#include <string>
#include <vector>

#include "shape/image.hpp"

namespace shape {

/// Number of features per pixel.
inline constexpr int kNumPixelFeatures = 26;

/// Pixel classes, in the order of PixelProbabilities' planes.
enum class PixelClass : int { kMatrix = 0, kInterior = 1, kEdge = 2 };

/// Features of every pixel: #pixels by kNumPixelFeatures, row-major (pixel y * width + x).
/// \throws std::invalid_argument for an empty image.
std::vector<float> pixel_features(const Image& image);

/// Settings of train_grain_classifier().
struct GrainTrainingSettings {
  int samples_per_class = 6000;  ///< per photo and class, drawn uniformly (fewer if scarce)
  /// Of the interior class's samples, this fraction is drawn per grain (a grain at random,
  /// then one of its pixels), the rest per pixel: drawn per pixel, the few large grains give
  /// most samples and the forest misses small dark grains (held-out count -24.8 % at 0;
  /// -8.0 % at 0.5, shape/README.md). In [0, 1].
  double per_grain_fraction = 0.5;
  int n_trees = 30;               ///< forest size, >= 1
  int max_depth = 10;             ///< tree depth, >= 1
  int min_sample_count = 20;      ///< smallest node split, >= 1
  std::uint64_t seed = 20240611;  ///< sampling seed (training is deterministic)
};

/// Trains the forest on photos and their instance masks (same sizes; 0 = matrix).
/// Returns the model as text (gangue.grain_forest/1: per tree its nodes, compact).
/// \throws std::invalid_argument for mismatched sizes, no photos or bad settings.
std::string train_grain_classifier(const std::vector<Image>& photos,
                                   const std::vector<LabelImage>& masks,
                                   const GrainTrainingSettings& settings = {});

/// Class probabilities per pixel (vote fractions of the forest), row-major planes.
struct PixelProbabilities {
  int width = 0, height = 0;
  std::vector<float> matrix;    ///< P(matrix) [-]
  std::vector<float> interior;  ///< P(grain interior) [-]
  std::vector<float> edge;      ///< P(grain edge) [-]
};

/// Classifies every pixel with the model (text of train_grain_classifier(); empty = the
/// built-in model, trained by scripts/train_packed_model.sh on the imagegrains tiles of
/// samples/shape/packed_bed/).
/// \throws std::invalid_argument for an empty image or a model that cannot be read.
PixelProbabilities classify_pixels(const Image& image, const std::string& model_text = "");

/// The built-in model's text (compiled in from shape/models/packed_bed_rf.txt; empty in a
/// build made before the model was trained).
const std::string& builtin_grain_model();

}  // namespace shape

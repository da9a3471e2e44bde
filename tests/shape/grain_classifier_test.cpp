#include "shape/grain_classifier.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace shape {
namespace {

// Dark discs (grains) on a light speckled matrix, and their instance mask.
void scene(int seed, Image& img, LabelImage& mask) {
  const int w = 96, h = 96;
  img = Image{w, h, 3, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  mask = LabelImage{w, h, std::vector<std::int32_t>(static_cast<std::size_t>(w) * h, 0)};
  const double cx[3] = {25.0 + seed, 65, 40}, cy[3] = {25, 35.0 + seed, 70}, r[3] = {14, 12, 16};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int l = 0;
      for (int k = 0; k < 3; ++k)
        if (std::hypot(x - cx[k], y - cy[k]) < r[k]) l = k + 1;
      const int speckle = ((x * 7 + y * 13 + seed) % 5) * 12;
      const int v = l ? 70 : 170 + speckle;
      for (int c = 0; c < 3; ++c)
        img.data[(static_cast<std::size_t>(y) * w + x) * 3 + c] = static_cast<std::uint8_t>(v);
      mask.labels[static_cast<std::size_t>(y) * w + x] = l;
    }
}

TEST(GrainClassifier, FeaturesHaveTheDocumentedCount) {
  Image img;
  LabelImage mask;
  scene(0, img, mask);
  EXPECT_EQ(pixel_features(img).size(), static_cast<std::size_t>(96 * 96 * kNumPixelFeatures));
  EXPECT_THROW(pixel_features(Image{}), std::invalid_argument);
}

// Trained on two scenes, a third is classified: disc centres interior, far matrix matrix,
// probabilities summing to 1; the same data give the same model text.
TEST(GrainClassifier, LearnsInteriorEdgeAndMatrixDeterministically) {
  std::vector<Image> imgs(2);
  std::vector<LabelImage> masks(2);
  scene(0, imgs[0], masks[0]);
  scene(3, imgs[1], masks[1]);
  GrainTrainingSettings st;
  st.samples_per_class = 800;
  st.n_trees = 10;
  const std::string model = train_grain_classifier(imgs, masks, st);
  EXPECT_EQ(model, train_grain_classifier(imgs, masks, st));
  Image test;
  LabelImage truth;
  scene(1, test, truth);
  const PixelProbabilities p = classify_pixels(test, model);
  auto at = [&](const std::vector<float>& v, int x, int y) { return v[y * 96 + x]; };
  EXPECT_GT(at(p.interior, 26, 25), 0.8);   // a disc centre
  EXPECT_GT(at(p.matrix, 90, 90), 0.8);     // far from every disc
  EXPECT_GT(at(p.edge, 26, 25 - 14), 0.5);  // on the first disc's rim
  for (std::size_t i = 0; i < p.matrix.size(); ++i)
    ASSERT_NEAR(p.matrix[i] + p.interior[i] + p.edge[i], 1.0, 1e-4);
  EXPECT_THROW(train_grain_classifier(imgs, {}), std::invalid_argument);
  // Drawing the interior samples per grain or per pixel changes the forest; either is
  // deterministic, and a fraction outside [0, 1] is refused.
  GrainTrainingSettings per_pixel = st;
  per_pixel.per_grain_fraction = 0;
  EXPECT_NE(train_grain_classifier(imgs, masks, per_pixel), model);
  per_pixel.per_grain_fraction = 1.2;
  EXPECT_THROW(train_grain_classifier(imgs, masks, per_pixel), std::invalid_argument);
  EXPECT_THROW(classify_pixels(test, "gangue.grain_forest/1 26 1\n1\n5 0 0 0 0\n"),
               std::invalid_argument);
}

TEST(GrainClassifier, BuiltInModelIsCompiledIn) {
  EXPECT_EQ(builtin_grain_model().rfind("gangue.grain_forest/1 26 ", 0), 0u);
}

}  // namespace
}  // namespace shape

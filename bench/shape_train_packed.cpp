// shape_train_packed OUT.yml PHOTO MASK [PHOTO MASK ...]: trains the packed-bed pixel
// classifier (shape/grain_classifier.hpp) on photos and their instance masks and writes the
// model; `shape_train_packed --to-png MASK.tif MASK.png` rewrites a mask as a 16-bit PNG.
// scripts/train_packed_model.sh runs it on the training split of samples/shape/packed_bed.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "shape/grain_classifier.hpp"
#include "shape/image.hpp"

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--to-png") {  // a mask as a 16-bit PNG
    try {
      const std::vector<std::uint8_t> png =
          shape::encode_label_png(shape::read_label_image(argv[2]));
      std::ofstream(argv[3], std::ios::binary)
          .write(reinterpret_cast<const char*>(png.data()),
                 static_cast<std::streamsize>(png.size()));
    } catch (const std::exception& e) {
      std::cerr << "shape_train_packed: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  if (argc < 4 || argc % 2 != 0) {
    std::cerr << "usage: shape_train_packed OUT.yml PHOTO MASK [PHOTO MASK ...]\n";
    return 2;
  }
  try {
    std::vector<shape::Image> photos;
    std::vector<shape::LabelImage> masks;
    for (int i = 2; i + 1 < argc; i += 2) {
      photos.push_back(shape::read_image(argv[i]));
      masks.push_back(shape::read_label_image(argv[i + 1]));
      std::cout << "training on " << argv[i] << "\n";
    }
    const std::string model = shape::train_grain_classifier(photos, masks);
    std::ofstream out(argv[1], std::ios::binary);
    out << model;
    if (!out) throw std::runtime_error(std::string(argv[1]) + ": cannot write");
    std::cout << "wrote " << argv[1] << " (" << model.size() << " bytes)\n";
  } catch (const std::exception& e) {
    std::cerr << "shape_train_packed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

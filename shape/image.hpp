#pragma once
/// \file Plain 8-bit images and integer label images, read from files with OpenCV but
/// handed around as plain data so that no cv::Mat crosses the module boundary.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace shape {

/// An 8-bit image, row-major, channels interleaved in B, G, R order (OpenCV's); pixel (x, y)
/// channel c is data[(y * width + x) * channels + c]. Pixel centres sit at integer (x, y) [px].
struct Image {
  int width = 0;                   ///< [px]
  int height = 0;                  ///< [px]
  int channels = 0;                ///< 1 (grey) or 3 (BGR)
  std::vector<std::uint8_t> data;  ///< width * height * channels values
};

/// An integer label image: 0 = background, k > 0 = particle k. Row-major [px].
struct LabelImage {
  int width = 0;                     ///< [px]
  int height = 0;                    ///< [px]
  std::vector<std::int32_t> labels;  ///< width * height values
};

/// Reads a photograph as a 3-channel BGR image (an alpha channel is dropped, grey is expanded).
/// \throws std::runtime_error naming the file when it cannot be opened or read;
/// \throws std::invalid_argument naming the file when its content is not a decodable image.
Image read_image(const std::filesystem::path& file);

/// Reads an instance-label image (e.g. a 32-bit TIFF or 8/16-bit PNG of particle ids).
/// \throws as read_image; also std::invalid_argument for a colour or floating-point file.
LabelImage read_label_image(const std::filesystem::path& file);

/// Encodes an image as PNG bytes. \throws std::runtime_error if encoding fails.
std::vector<std::uint8_t> encode_png(const Image& image);

}  // namespace shape

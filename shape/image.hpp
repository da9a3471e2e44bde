#pragma once
/// \file Plain 8-bit images and integer label images, read from files with OpenCV but
/// handed around as plain data so that no cv::Mat crosses the module boundary.

#include <cstdint>
#include <filesystem>
#include <utility>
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

/// Largest image the readers accept [px]: 2^28 (268 Mpx, 0.8 GB in colour). A header that
/// declares more is refused before anything is allocated (OpenCV itself would allocate up to
/// 2^30 px for a 20-byte file claiming so).
inline constexpr long long kMaxImagePixels = 1LL << 28;

/// Width and height a PNG, JPEG, BMP, TIFF or PNM (PBM/PGM/PPM) header declares, without
/// decoding; {0, 0} when the format is not one of those or the header is cut short.
std::pair<long long, long long> declared_image_size(const std::vector<std::uint8_t>& bytes);

/// Reads a photograph as a 3-channel BGR image (an alpha channel is dropped, grey is expanded).
/// \throws std::runtime_error naming the file when it cannot be opened or read;
/// \throws std::invalid_argument naming the file when its content is not a decodable image
/// or its header declares more than kMaxImagePixels.
Image read_image(const std::filesystem::path& file);

/// Reads an instance-label image (e.g. a 32-bit TIFF or 8/16-bit PNG of particle ids).
/// \throws as read_image; also std::invalid_argument for a colour or floating-point file.
LabelImage read_label_image(const std::filesystem::path& file);

/// Encodes an image as PNG bytes. \throws std::runtime_error if encoding fails.
std::vector<std::uint8_t> encode_png(const Image& image);

/// Encodes a label image as a 16-bit single-channel PNG (0 = background, k = particle k), the
/// form ImageGrains and segmenteverygrain exchange; read_label_image() reads it back.
/// \throws std::invalid_argument for a label outside [0, 65535] (naming it and its pixel);
/// std::runtime_error if encoding fails.
std::vector<std::uint8_t> encode_label_png(const LabelImage& labels);

}  // namespace shape

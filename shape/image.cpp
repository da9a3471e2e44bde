#include "shape/image.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace shape {
namespace {

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::runtime_error(file.string() + ": not a readable file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the file for reading");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(file.string() + ": read error");
  if (bytes.empty()) throw std::invalid_argument(file.string() + ": empty file, not an image");
  return bytes;
}

cv::Mat decode(const std::filesystem::path& file, int flags) {
  const std::vector<std::uint8_t> bytes = read_bytes(file);
  const auto [w, h] = declared_image_size(bytes);
  if (w > 0 && h > 0 && (w > kMaxImagePixels / h))
    throw std::invalid_argument(file.string() + ": the header declares " + std::to_string(w) +
                                " x " + std::to_string(h) + " px, more than the " +
                                std::to_string(kMaxImagePixels / 1000000) +
                                " Mpx this reader accepts (corrupt header, or resize the photo)");
  cv::Mat m;
  try {
    m = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(file.string() + ": cannot decode the image: " + e.what());
  }
  if (m.empty())
    throw std::invalid_argument(file.string() +
                                ": not an image OpenCV can decode (PNG, JPEG, TIFF, BMP...)");
  return m;
}

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) |
         (std::uint32_t(b[at + 2]) << 8) | b[at + 3];
}
std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t(b[at + 3]) << 24) | (std::uint32_t(b[at + 2]) << 16) |
         (std::uint32_t(b[at + 1]) << 8) | b[at];
}

}  // namespace

std::pair<long long, long long> declared_image_size(const std::vector<std::uint8_t>& b) {
  const std::size_t n = b.size();
  // PNG: signature, then the IHDR chunk: width and height big-endian at bytes 16 and 20.
  static const std::uint8_t png[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  if (n >= 24 && std::equal(png, png + 8, b.begin())) {
    if (!(b[12] == 'I' && b[13] == 'H' && b[14] == 'D' && b[15] == 'R')) return {0, 0};
    return {be32(b, 16), be32(b, 20)};
  }
  // BMP: "BM", width and height (signed; negative height = top-down) at 18 and 22.
  if (n >= 26 && b[0] == 'B' && b[1] == 'M') {
    const auto w = static_cast<std::int32_t>(le32(b, 18));
    const auto h = static_cast<std::int32_t>(le32(b, 22));
    return {std::llabs(w), std::llabs(h)};
  }
  // JPEG: walk the markers to the first start-of-frame (SOF0..SOF15 except DHT/JPG/DAC).
  if (n >= 4 && b[0] == 0xff && b[1] == 0xd8) {
    std::size_t at = 2;
    while (at + 9 <= n) {
      if (b[at] != 0xff) return {0, 0};
      const std::uint8_t m = b[at + 1];
      if (m == 0xff) {  // fill byte
        ++at;
        continue;
      }
      const std::size_t len = (std::size_t(b[at + 2]) << 8) | b[at + 3];
      if (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc)
        return {(long long)(b[at + 7]) << 8 | b[at + 8], (long long)(b[at + 5]) << 8 | b[at + 6]};
      if (len < 2) return {0, 0};
      at += 2 + len;
    }
    return {0, 0};
  }
  // TIFF: byte order, 42, offset of the first IFD; tags 256 (width) and 257 (height).
  if (n >= 8 && ((b[0] == 'I' && b[1] == 'I') || (b[0] == 'M' && b[1] == 'M'))) {
    const bool le = b[0] == 'I';
    auto u16 = [&](std::size_t at) -> std::uint32_t {
      return le ? (std::uint32_t(b[at + 1]) << 8 | b[at]) : (std::uint32_t(b[at]) << 8 | b[at + 1]);
    };
    auto u32 = [&](std::size_t at) { return le ? le32(b, at) : be32(b, at); };
    if (u16(2) != 42) return {0, 0};
    const std::size_t ifd = u32(4);
    if (ifd + 2 > n) return {0, 0};
    const std::size_t count = u16(ifd);
    long long w = 0, h = 0;
    for (std::size_t k = 0; k < count && ifd + 2 + 12 * (k + 1) <= n; ++k) {
      const std::size_t e = ifd + 2 + 12 * k;
      const std::uint32_t tag = u16(e), type = u16(e + 2);
      const long long v = type == 3 ? u16(e + 8) : (type == 4 ? u32(e + 8) : 0);
      if (tag == 256) w = v;
      if (tag == 257) h = v;
    }
    return {w, h};
  }
  // PNM: "P1".."P6", whitespace and comments, width, height (ASCII).
  if (n >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') {
    std::size_t at = 2;
    long long dims[2] = {0, 0};
    for (long long& d : dims) {
      while (at < n && (std::isspace(b[at]) || b[at] == '#')) {
        if (b[at] == '#')
          while (at < n && b[at] != '\n') ++at;
        else
          ++at;
      }
      if (at >= n || !std::isdigit(b[at])) return {0, 0};
      while (at < n && std::isdigit(b[at]) && d < (1LL << 40)) d = d * 10 + (b[at++] - '0');
    }
    return {dims[0], dims[1]};
  }
  return {0, 0};
}

Image read_image(const std::filesystem::path& file) {
  cv::Mat m = decode(file, cv::IMREAD_COLOR);
  Image img;
  img.width = m.cols;
  img.height = m.rows;
  img.channels = 3;
  if (!m.isContinuous()) m = m.clone();
  img.data.assign(m.data, m.data + m.total() * 3);
  return img;
}

LabelImage read_label_image(const std::filesystem::path& file) {
  cv::Mat m = decode(file, cv::IMREAD_UNCHANGED);
  if (m.channels() != 1)
    throw std::invalid_argument(file.string() + ": a label image must have one channel, it has " +
                                std::to_string(m.channels()));
  if (m.depth() == CV_32F || m.depth() == CV_64F)
    throw std::invalid_argument(file.string() + ": a label image must hold integers");
  cv::Mat l;
  m.convertTo(l, CV_32S);
  LabelImage out;
  out.width = l.cols;
  out.height = l.rows;
  out.labels.assign(l.ptr<std::int32_t>(), l.ptr<std::int32_t>() + l.total());
  return out;
}

std::vector<std::uint8_t> encode_png(const Image& image) {
  const int type = image.channels == 1 ? CV_8UC1 : (image.channels == 3 ? CV_8UC3 : CV_8UC4);
  const cv::Mat m(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()));
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", m, png)) throw std::runtime_error("PNG encoding failed");
  return png;
}

std::vector<std::uint8_t> encode_label_png(const LabelImage& labels) {
  if (labels.width <= 0 || labels.height <= 0 ||
      labels.labels.size() != static_cast<std::size_t>(labels.width) * labels.height)
    throw std::invalid_argument("encode_label_png: empty or inconsistent label image (" +
                                std::to_string(labels.width) + " x " +
                                std::to_string(labels.height) + ", " +
                                std::to_string(labels.labels.size()) + " labels)");
  cv::Mat m(labels.height, labels.width, CV_16U);
  for (int y = 0; y < labels.height; ++y)
    for (int x = 0; x < labels.width; ++x) {
      const std::int32_t l = labels.labels[static_cast<std::size_t>(y) * labels.width + x];
      if (l < 0 || l > 65535)
        throw std::invalid_argument("encode_label_png: label " + std::to_string(l) + " at (" +
                                    std::to_string(x) + ", " + std::to_string(y) +
                                    ") does not fit 16 bits (0..65535)");
      m.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(l);
    }
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", m, png)) throw std::runtime_error("PNG encoding failed");
  return png;
}

}  // namespace shape

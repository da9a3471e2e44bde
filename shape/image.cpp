#include "shape/image.hpp"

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

}  // namespace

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

}  // namespace shape

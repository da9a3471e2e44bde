#include "shape/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace shape {

Image draw_overlay(const Image& photo, const std::vector<OverlayItem>& items,
                   const std::string& title) {
  const int type = photo.channels == 1 ? CV_8UC1 : CV_8UC3;
  cv::Mat src(photo.height, photo.width, type, const_cast<std::uint8_t*>(photo.data.data()));
  cv::Mat img;
  if (photo.channels == 1)
    cv::cvtColor(src, img, cv::COLOR_GRAY2BGR);
  else
    img = src.clone();
  static const cv::Scalar kPalette[] = {{0, 255, 0},   {0, 165, 255}, {255, 0, 255},
                                        {255, 255, 0}, {0, 0, 255},   {255, 255, 255}};
  const double scale = std::max(0.35, std::min(img.cols, img.rows) / 1200.0);
  const int thick = std::max(1, static_cast<int>(std::lround(scale * 2)));
  constexpr int kShift = 4;
  for (const OverlayItem& it : items) {
    if (it.outline_px.rows() < 3) continue;
    std::vector<cv::Point> poly(it.outline_px.rows());
    for (Eigen::Index i = 0; i < it.outline_px.rows(); ++i)
      poly[i] = cv::Point(static_cast<int>(std::lround(it.outline_px(i, 0) * (1 << kShift))),
                          static_cast<int>(std::lround(it.outline_px(i, 1) * (1 << kShift))));
    const cv::Scalar col = kPalette[std::clamp(it.colour, 0, 5)];
    cv::polylines(img, std::vector<std::vector<cv::Point>>{poly}, true, col, thick, cv::LINE_AA,
                  kShift);
    const Eigen::Vector2d c = it.outline_px.colwise().mean();
    const cv::Point org(static_cast<int>(c.x()) - static_cast<int>(8 * scale),
                        static_cast<int>(c.y()));
    for (const auto& [text, dy] :
         {std::pair{it.id > 0 ? std::to_string(it.id) : std::string(), 0.0},
          std::pair{it.label, 18.0}}) {
      if (text.empty()) continue;
      const cv::Point o = org + cv::Point(0, static_cast<int>(dy * scale * 1.4));
      cv::putText(img, text, o, cv::FONT_HERSHEY_SIMPLEX, 0.45 * scale * 1.4, cv::Scalar(0, 0, 0),
                  thick + 2, cv::LINE_AA);
      cv::putText(img, text, o, cv::FONT_HERSHEY_SIMPLEX, 0.45 * scale * 1.4, col, thick,
                  cv::LINE_AA);
    }
  }
  if (!title.empty()) {
    const cv::Point o(8, static_cast<int>(22 * scale * 1.4));
    cv::putText(img, title, o, cv::FONT_HERSHEY_SIMPLEX, 0.55 * scale * 1.4, cv::Scalar(0, 0, 0),
                thick + 2, cv::LINE_AA);
    cv::putText(img, title, o, cv::FONT_HERSHEY_SIMPLEX, 0.55 * scale * 1.4,
                cv::Scalar(255, 255, 255), thick, cv::LINE_AA);
  }
  Image out;
  out.width = img.cols;
  out.height = img.rows;
  out.channels = 3;
  out.data.assign(img.data, img.data + img.total() * 3);
  return out;
}

}  // namespace shape

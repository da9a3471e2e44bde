#pragma once
/// \file Internal to shape/ (OpenCV types): a photo's grey levels inside a search region, for
/// the scale finders (ruler.cpp, scale_card.cpp).

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "shape/image.hpp"
#include "shape/ruler.hpp"

namespace shape {

struct GreyRegion {
  cv::Mat grey8;                 ///< CV_8U grey levels of the region (a copy)
  Eigen::Vector2d offset{0, 0};  ///< the region's corner in the photo [px]
};

/// The grey levels of `photo` (grey or BGR) inside `region` (absent or empty: the whole
/// photo). \throws std::invalid_argument, starting with `who`, for an empty photo, an
/// unsupported channel count or a region outside the photo.
GreyRegion grey_region(const Image& photo, std::optional<PixelRect> region, const char* who);

}  // namespace shape

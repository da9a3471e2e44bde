#pragma once
/// \file Overlay drawing: each outline, its particle id and class on a copy of the photo, so a
/// person can check a segmentation by eye.

#include <string>
#include <vector>

#include "shape/contour.hpp"
#include "shape/image.hpp"

namespace shape {

/// One particle to draw.
struct OverlayItem {
  Outline outline_px;  ///< image coordinates [px]
  int id = 0;          ///< drawn at the centroid (not drawn when <= 0)
  std::string label;   ///< drawn under the id (e.g. the class)
  int colour = 0;      ///< palette index (e.g. the ShapeClass value)
};

/// Returns the photo (BGR) with the items drawn; a title line at the top-left if not empty.
Image draw_overlay(const Image& photo, const std::vector<OverlayItem>& items,
                   const std::string& title = "");

}  // namespace shape

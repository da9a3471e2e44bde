#include "shape/overlay.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace shape {
namespace {

TEST(Overlay, DrawsOutlineOnACopy) {
  const Image photo{120, 80, 3, std::vector<std::uint8_t>(120 * 80 * 3, 0)};
  const Image ov =
      draw_overlay(photo, {{test::ellipse_outline(30, 20, 200, 60, 40), 7, "cone", 1}}, "t");
  ASSERT_EQ(ov.width, 120);
  ASSERT_EQ(ov.height, 80);
  // The outline passes through (90, 40): some channel is lit there.
  const std::size_t i = (40 * 120 + 90) * 3;
  EXPECT_GT(ov.data[i] + ov.data[i + 1] + ov.data[i + 2], 100);
  EXPECT_EQ(photo.data[i], 0);  // the input is untouched
}

}  // namespace
}  // namespace shape

#include "shape/image.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace shape {
namespace {

namespace fs = std::filesystem;

TEST(Image, MissingFileIsAnIoErrorNamingIt) {
  try {
    read_image("/nonexistent/particles.png");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/particles.png"), std::string::npos);
  }
}

TEST(Image, NonImageIsInvalidArgumentNamingIt) {
  const fs::path p = fs::temp_directory_path() / "gangue_shape_not_an_image.png";
  std::ofstream(p) << "this is not a PNG";
  try {
    read_image(p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos);
  }
  fs::remove(p);
}

TEST(Image, PngRoundTrip) {
  Image img{4, 3, 3, std::vector<std::uint8_t>(36)};
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(i * 7);
  const auto png = encode_png(img);
  const fs::path p = fs::temp_directory_path() / "gangue_shape_roundtrip.png";
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size());
  const Image back = read_image(p);
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.data, img.data);
  fs::remove(p);
}

}  // namespace
}  // namespace shape

#include "shape/image.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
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

// Headers are read for their declared size before any decoding, so a 20-byte file that
// claims a 30000 x 30000 image is refused at once instead of allocating 2.7 GB.
TEST(Image, DeclaredSizeOfEachHeaderFormat) {
  Image img{37, 21, 3, std::vector<std::uint8_t>(37 * 21 * 3, 100)};
  EXPECT_EQ(declared_image_size(encode_png(img)), std::make_pair(37LL, 21LL));
  auto bytes = [](std::initializer_list<int> v) {
    std::vector<std::uint8_t> b;
    for (int x : v) b.push_back(static_cast<std::uint8_t>(x));
    return b;
  };
  // JPEG: SOI, an APP0 of 16 bytes, then SOF0 (length 17, precision 8, height 480, width 640).
  std::vector<std::uint8_t> jpg = bytes({0xff, 0xd8, 0xff, 0xe0, 0x00, 0x10});
  jpg.resize(jpg.size() + 14, 0);
  for (int x : {0xff, 0xc0, 0x00, 0x11, 0x08, 0x01, 0xe0, 0x02, 0x80, 0x03}) jpg.push_back(x);
  EXPECT_EQ(declared_image_size(jpg), std::make_pair(640LL, 480LL));
  // BMP: width 300 at byte 18, height -200 (top-down) at byte 22.
  std::vector<std::uint8_t> bmp(54, 0);
  bmp[0] = 'B';
  bmp[1] = 'M';
  bmp[18] = 0x2c;
  bmp[19] = 0x01;
  const std::int32_t minus200 = -200;
  std::memcpy(&bmp[22], &minus200, 4);
  EXPECT_EQ(declared_image_size(bmp), std::make_pair(300LL, 200LL));
  // TIFF (little-endian): IFD at 8 with ImageWidth (SHORT 640) and ImageLength (LONG 480).
  const std::vector<std::uint8_t> tif =
      bytes({'I', 'I',  42,   0, 8, 0, 0, 0, 2, 0, 0, 1, 3, 0,    1,    0, 0,
             0,   0x80, 0x02, 0, 0, 1, 1, 4, 0, 1, 0, 0, 0, 0xe0, 0x01, 0, 0});
  EXPECT_EQ(declared_image_size(tif), std::make_pair(640LL, 480LL));
  const std::string pgm = "P5\n# a comment\n30000 29000\n255\n";
  EXPECT_EQ(declared_image_size(std::vector<std::uint8_t>(pgm.begin(), pgm.end())),
            std::make_pair(30000LL, 29000LL));
  // A PNG signature followed by anything but an IHDR chunk declares nothing.
  const std::string junk = "\x89PNG\r\n\x1a\n but then nothing an image holds";
  EXPECT_EQ(declared_image_size(std::vector<std::uint8_t>(junk.begin(), junk.end())),
            std::make_pair(0LL, 0LL));
  const std::string text = "photo,id\n1,2\n";
  EXPECT_EQ(declared_image_size(std::vector<std::uint8_t>(text.begin(), text.end())),
            std::make_pair(0LL, 0LL));
  EXPECT_EQ(declared_image_size(bytes({0xff, 0xd8})), std::make_pair(0LL, 0LL));
}

TEST(Image, HugeDeclaredSizeIsRefusedNamingTheFile) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() /
                                  ("gangue_huge_" + std::to_string(::getpid()) + ".pgm");
  std::ofstream(f, std::ios::binary) << "P5\n30000 30000\n255\n";
  try {
    read_image(f);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f.string()), std::string::npos) << m;
    EXPECT_NE(m.find("30000 x 30000"), std::string::npos) << m;
  }
  std::filesystem::remove(f);
}

// Label images go out as 16-bit PNG and come back unchanged (ids above 255 included).
TEST(Image, LabelPngRoundTripsSixteenBitIds) {
  LabelImage l{5, 3, {0, 1, 1, 0, 300, 0, 65535, 2, 2, 0, 0, 0, 0, 7, 7}};
  const std::vector<std::uint8_t> png = encode_label_png(l);
  EXPECT_EQ(declared_image_size(png), std::make_pair(5LL, 3LL));
  const std::filesystem::path f = std::filesystem::temp_directory_path() /
                                  ("gangue_labels_" + std::to_string(::getpid()) + ".png");
  std::ofstream(f, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const LabelImage back = read_label_image(f);
  std::filesystem::remove(f);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.labels, l.labels);
  l.labels[3] = 70000;
  EXPECT_THROW(encode_label_png(l), std::invalid_argument);
  EXPECT_THROW(encode_label_png(LabelImage{}), std::invalid_argument);
}

}  // namespace
}  // namespace shape

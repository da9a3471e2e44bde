// `gangue shape --marker`: a known-size disc in the photo sets its scale and is not counted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/pipelines/subprocess_util.hpp"

namespace {

namespace fs = std::filesystem;
using test_subprocess::slurp;
using test_subprocess::spawn;
using test_subprocess::wait_for;

struct Blob {
  double cx, cy, a, b, angle;  // ellipse semi-axes [px]
};

/// A grey PGM photo (light background) of dark ellipses, 4x4 supersampled edges.
void write_pgm(const fs::path& file, int w, int h, const std::vector<Blob>& blobs) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int s = 0; s < 16; ++s) {
        const double X = x - 0.5 + (s % 4 + 0.5) / 4, Y = y - 0.5 + (s / 4 + 0.5) / 4;
        for (const Blob& b : blobs) {
          const double c = std::cos(b.angle), sn = std::sin(b.angle);
          const double u = ((X - b.cx) * c + (Y - b.cy) * sn) / b.a;
          const double v = (-(X - b.cx) * sn + (Y - b.cy) * c) / b.b;
          if (u * u + v * v < 1) {
            ++in;
            break;
          }
        }
      }
      px[static_cast<std::size_t>(y) * w + x] =
          static_cast<unsigned char>(std::lround(215 - (215 - 55) * in / 16.0));
    }
  std::ofstream out(file, std::ios::binary);
  out << "P5\n" << w << " " << h << "\n255\n";
  out.write(reinterpret_cast<const char*>(px.data()), static_cast<std::streamsize>(px.size()));
}

TEST(GangueShape, MarkerSetsTheScaleAndIsNotAParticle) {
  const fs::path dir = fs::temp_directory_path() / ("gangue_shape_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A 25 mm disc of 100 px diameter (0.25 mm/px) and three elongated grains.
  write_pgm(dir / "grains.pgm", 640, 400,
            {{110, 110, 50, 50, 0}, {330, 120, 70, 38, 0.4}, {500, 260, 60, 30, -0.7},
             {220, 300, 55, 35, 1.2}});
  const fs::path log = dir / "log.txt";
  const fs::path out = dir / "out";
  ASSERT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "grains.pgm").string(), "--marker",
                            "disc:25", "--out", out.string(), "-q"},
                           log)),
            0)
      << slurp(log);
  const std::string csv = slurp(out / "particles.csv");
  int rows = 0;
  for (char c : csv) rows += c == '\n';
  EXPECT_EQ(rows, 1 + 3) << csv;  // header + three grains, the marker left out
  const auto lib = nlohmann::json::parse(slurp(out / "library.json"));
  int counted = 0;
  for (const auto& c : lib.at("classes")) counted += c.value("count", 0);
  EXPECT_EQ(counted, 3) << "the library counts the grains only";
  std::ifstream in(out / "particles.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  // mm_per_px is the 4th column.
  std::size_t p = 0;
  for (int k = 0; k < 3; ++k) p = row.find(',', p) + 1;
  EXPECT_NEAR(std::stod(row.substr(p)), 0.25, 0.0025) << row;
  EXPECT_TRUE(fs::exists(out / "overlays" / "grains.png"));

  // A marker that is not there: a message naming the photo, the photo stays unscaled.
  std::ofstream(log, std::ios::trunc).close();
  write_pgm(dir / "nodisc.pgm", 400, 300, {{200, 150, 70, 38, 0.4}});
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "nodisc.pgm").string(), "--marker",
                            "disc:25", "--out", (dir / "out2").string(), "-q"},
                           log)),
            0);
  EXPECT_NE(slurp(log).find("nodisc.pgm: --marker disc:25: no outline looks like the disc"),
            std::string::npos)
      << slurp(log);
  // Bad marker text and the marker with --mm-per-px are refused before anything is written.
  std::ofstream(log, std::ios::trunc).close();
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "grains.pgm").string(), "--marker",
                            "disk:25", "--out", (dir / "out3").string()},
                           log)),
            1);
  EXPECT_NE(slurp(log).find("disk:25"), std::string::npos) << slurp(log);
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "grains.pgm").string(), "--marker",
                            "disc:25", "--mm-per-px", "0.3", "--out", (dir / "out4").string()},
                           log)),
            1);
  EXPECT_FALSE(fs::exists(dir / "out3"));
  EXPECT_FALSE(fs::exists(dir / "out4"));
  fs::remove_all(dir);
}

}  // namespace

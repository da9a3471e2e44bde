// Writes the seed corpora of fuzz_mesh and fuzz_image (tiny valid inputs of each format).
// Not part of the build; run once after changing it:
//   g++ -std=c++20 tests/fuzz/make_seeds.cpp $(pkg-config --cflags --libs opencv4) -o /tmp/seeds
//   /tmp/seeds tests/fuzz/corpus
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using V3 = std::array<float, 3>;
using Tri = std::array<int, 3>;

// Outward-oriented unit tetrahedron and cube (as triangles).
const std::vector<V3> kTetV = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<Tri> kTetF = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
const std::vector<V3> kCubeV = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const std::vector<std::array<int, 4>> kCubeQ = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// The fuzzer's first byte picks the format: '0' obj, '1' off, '2' ply, '3' stl.
void mesh_seeds(const fs::path& dir) {
  fs::create_directories(dir);
  std::ostringstream obj;
  obj << "0# tetrahedron\n";
  for (const V3& v : kTetV) obj << "v " << v[0] << ' ' << v[1] << ' ' << v[2] << "\n";
  for (const Tri& f : kTetF) obj << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << "\n";
  write(dir / "tet.obj", obj.str());
  std::ostringstream cube;
  cube << "0o cube\n";
  for (const V3& v : kCubeV) cube << "v " << v[0] << ' ' << v[1] << ' ' << v[2] << "\n";
  cube << "vn 0 0 1\n";
  for (const auto& q : kCubeQ)
    cube << "f " << q[0] + 1 << "//1 " << q[1] + 1 << "//1 " << q[2] + 1 << "//1 " << q[3] + 1
         << "//1\n";
  write(dir / "cube_quads.obj", cube.str());
  std::ostringstream off;
  off << "1OFF\n" << kCubeV.size() << ' ' << kCubeQ.size() << " 0\n";
  for (const V3& v : kCubeV) off << v[0] << ' ' << v[1] << ' ' << v[2] << "\n";
  for (const auto& q : kCubeQ)
    off << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << "\n";
  write(dir / "cube.off", off.str());
  auto ply_header = [](const std::string& format) {
    std::ostringstream h;
    h << "ply\nformat " << format << " 1.0\nelement vertex " << kTetV.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << kTetF.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
    return h.str();
  };
  std::ostringstream ply;
  ply << "2" << ply_header("ascii");
  for (const V3& v : kTetV) ply << v[0] << ' ' << v[1] << ' ' << v[2] << "\n";
  for (const Tri& f : kTetF) ply << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << "\n";
  write(dir / "tet_ascii.ply", ply.str());
  std::string bply = "2" + ply_header("binary_little_endian");
  for (const V3& v : kTetV) bply.append(reinterpret_cast<const char*>(v.data()), 12);
  for (const Tri& f : kTetF) {
    bply += char(3);
    bply.append(reinterpret_cast<const char*>(f.data()), 12);
  }
  write(dir / "tet_binary.ply", bply);
  auto normal = [](const Tri& f) {
    const V3 &a = kTetV[f[0]], &b = kTetV[f[1]], &c = kTetV[f[2]];
    const V3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    return V3{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  };
  std::ostringstream stl;
  stl << "3solid tet\n";
  for (const Tri& f : kTetF) {
    const V3 n = normal(f);
    stl << " facet normal " << n[0] << ' ' << n[1] << ' ' << n[2] << "\n  outer loop\n";
    for (int k : f)
      stl << "   vertex " << kTetV[k][0] << ' ' << kTetV[k][1] << ' ' << kTetV[k][2] << "\n";
    stl << "  endloop\n endfacet\n";
  }
  stl << "endsolid tet\n";
  write(dir / "tet_ascii.stl", stl.str());
  std::string bstl = "3" + std::string(80, ' ');
  const std::uint32_t n = kTetF.size();
  bstl.append(reinterpret_cast<const char*>(&n), 4);
  for (const Tri& f : kTetF) {
    const V3 nv = normal(f);
    bstl.append(reinterpret_cast<const char*>(nv.data()), 12);
    for (int k : f) bstl.append(reinterpret_cast<const char*>(kTetV[k].data()), 12);
    bstl += std::string(2, '\0');
  }
  write(dir / "tet_binary.stl", bstl);
}

void image_seeds(const fs::path& dir) {
  fs::create_directories(dir);
  // A dark pebble on a light, slightly uneven background, away from the border.
  cv::Mat photo(40, 48, CV_8UC3, cv::Scalar(200, 210, 215));
  cv::rectangle(photo, {0, 0}, {47, 6}, cv::Scalar(190, 200, 205), cv::FILLED);
  cv::ellipse(photo, {24, 20}, {13, 9}, 25, 0, 360, cv::Scalar(60, 70, 90), cv::FILLED);
  cv::circle(photo, {40, 32}, 3, cv::Scalar(80, 80, 80), cv::FILLED);  // a speck
  cv::imwrite((dir / "pebble.png").string(), photo);
  cv::imwrite((dir / "pebble.jpg").string(), photo, {cv::IMWRITE_JPEG_QUALITY, 70});
  cv::imwrite((dir / "pebble.bmp").string(), photo);
  cv::imwrite((dir / "pebble.ppm").string(), photo);
  cv::imwrite((dir / "pebble.tiff").string(), photo);
  cv::Mat grey;
  cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  cv::imwrite((dir / "pebble.pgm").string(), grey);
  cv::Mat rgba;
  cv::cvtColor(photo, rgba, cv::COLOR_BGR2BGRA);
  cv::imwrite((dir / "pebble_alpha.png").string(), rgba);
  // Two labelled particles, 16-bit PNG and 8-bit PGM.
  cv::Mat labels(24, 24, CV_16UC1, cv::Scalar(0));
  cv::circle(labels, {7, 8}, 5, cv::Scalar(1), cv::FILLED);
  cv::rectangle(labels, {13, 12}, {21, 20}, cv::Scalar(700), cv::FILLED);
  cv::imwrite((dir / "labels16.png").string(), labels);
  cv::Mat labels8;
  labels.convertTo(labels8, CV_8U, 1.0 / 4);
  cv::imwrite((dir / "labels8.pgm").string(), labels8);
  cv::imwrite((dir / "one_pixel.png").string(), cv::Mat(1, 1, CV_8UC1, cv::Scalar(7)));
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path root = argc > 1 ? argv[1] : "tests/fuzz/corpus";
  mesh_seeds(root / "mesh");
  image_seeds(root / "image");
  return 0;
}

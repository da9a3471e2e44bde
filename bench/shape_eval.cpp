// shape_eval: prints the figures of issue 18 for the shape stage (not a test).
//   shape_eval [SHARED_PHOTOS_DIR]   (default ../shared/data/photos beside the source tree)
// Sections: bed detection on every photo; more below.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "shape/bed.hpp"
#include "shape/image.hpp"
#include "shape/segment.hpp"
#include "shape/synthetic.hpp"

namespace fs = std::filesystem;
using namespace shape;

namespace {

std::vector<fs::path> images_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    const std::string stem = e.path().stem().string();
    if ((ext == ".jpg" || ext == ".JPG" || ext == ".png") &&
        stem.find("mask") == std::string::npos && stem.find("labels") == std::string::npos &&
        stem.find("-B") == std::string::npos)
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void bed_section(const fs::path& photos) {
  std::printf("== bed detection (--bed auto): packed when spread x texture >= %.2f\n",
              kPackedBedScore);
  auto row = [](const std::string& set, const std::string& name, const Image& img,
                const char* truth) {
    const Segmentation s = segment(img);
    const BedDecision d = detect_bed(s);
    std::printf("%-14.14s %-20.20s spread %.3f texture %.3f score %.3f -> %-8s (truth %s)%s\n",
                set.c_str(), name.c_str(), d.background_spread, d.background_texture, d.score,
                to_string(d.kind).c_str(), truth, to_string(d.kind) == truth ? "" : "  WRONG");
  };
  for (const char* set : {"imagegrains_FH", "segmenteverygrain", "roundness_toolbox_redboard",
                          "pebble_dataset_scans", "synthetic_binary_zheng_hryciw"}) {
    const bool packed =
        std::string(set) == "imagegrains_FH" || std::string(set) == "segmenteverygrain";
    for (const fs::path& p : images_in(photos / set))
      row(set, p.filename().string(), read_image(p), packed ? "packed" : "separate");
  }
  SyntheticSettings ss;
  for (int i = 0; i < n_synthetic_scenes(ss); i += 1)
    row("synthetic", make_synthetic_scene(ss, i).name, make_synthetic_scene(ss, i).plan,
        "separate");
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path photos = argc > 1
                              ? fs::path(argv[1])
                              : fs::path(GANGUE_SOURCE_DIR) / ".." / "shared" / "data" / "photos";
  bed_section(photos);
  return 0;
}

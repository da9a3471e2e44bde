// `gangue shape --marker`: a known-size disc in the photo sets its scale and is not counted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "shape/image.hpp"
#include "shape/synthetic.hpp"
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

/// A rendered ruler scene (shape/synthetic.hpp) as a PNG photo.
void write_ruler_scene(const fs::path& file, const shape::RulerSceneSettings& rs) {
  const std::vector<std::uint8_t> png = shape::encode_png(shape::make_ruler_scene(rs).photo);
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
}

TEST(GangueShape, MarkerSetsTheScaleAndIsNotAParticle) {
  const fs::path dir =
      fs::temp_directory_path() / ("gangue_shape_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A 25 mm disc of 100 px diameter (0.25 mm/px) and three elongated grains.
  write_pgm(dir / "grains.pgm", 640, 400,
            {{110, 110, 50, 50, 0},
             {330, 120, 70, 38, 0.4},
             {500, 260, 60, 30, -0.7},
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
  // labels/NAME.png: 16-bit, 0 background, each particle's pixels = its id in particles.csv;
  // the marker is not a particle, so its pixels are 0.
  std::set<int> csv_ids;
  for (std::ifstream rin(out / "particles.csv"); std::getline(rin, row);)
    if (row.rfind("grains.pgm,", 0) == 0) csv_ids.insert(std::stoi(row.substr(11)));
  const shape::LabelImage labels = shape::read_label_image(out / "labels" / "grains.png");
  ASSERT_EQ(labels.width, 640);
  ASSERT_EQ(labels.height, 400);
  std::map<int, int> n_px;
  for (int l : labels.labels)
    if (l) ++n_px[l];
  std::set<int> label_ids;
  for (const auto& [l, n] : n_px) label_ids.insert(l);
  EXPECT_EQ(label_ids, csv_ids);
  EXPECT_EQ(labels.labels[110 * 640 + 110], 0) << "the marker's centre";
  const int grain = labels.labels[120 * 640 + 330];
  EXPECT_GT(grain, 0);
  EXPECT_NEAR(n_px[grain], std::numbers::pi * 70 * 38, 0.03 * std::numbers::pi * 70 * 38);
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  const auto& bed = rep.at("photos").at(0).at("bed");
  EXPECT_EQ(bed.at("kind"), "separate");
  EXPECT_TRUE(bed.at("automatic").get<bool>());
  EXPECT_NE(bed.at("reason").get<std::string>().find("background spread"), std::string::npos);

  // A marker that is not there: a message naming the photo, the photo stays unscaled.
  std::ofstream(log, std::ios::trunc).close();
  write_pgm(dir / "nodisc.pgm", 400, 300, {{200, 150, 70, 38, 0.4}});
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "nodisc.pgm").string(), "--marker",
                            "disc:25", "--out", (dir / "out2").string(), "-q"},
                           log)),
            0);
  EXPECT_NE(slurp(log).find("nodisc.pgm: marker disc:25: no outline looks like the disc"),
            std::string::npos)
      << slurp(log);
  // Bad marker text and the marker with --mm-per-px are refused (exit 2: bad input) before
  // anything is written.
  std::ofstream(log, std::ios::trunc).close();
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "grains.pgm").string(), "--marker",
                            "disk:25", "--out", (dir / "out3").string()},
                           log)),
            2);
  EXPECT_NE(slurp(log).find("disk:25"), std::string::npos) << slurp(log);
  EXPECT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "grains.pgm").string(), "--marker",
                            "disc:25", "--mm-per-px", "0.3", "--out", (dir / "out4").string()},
                           log)),
            2);
  EXPECT_FALSE(fs::exists(dir / "out3"));
  EXPECT_FALSE(fs::exists(dir / "out4"));
  fs::remove_all(dir);
}

// `gangue shape --ruler 1`: a rendered ruler (1 mm every 8 px) sets the scale, report.json
// says so with its uncertainty; with --mm-per-px or --marker it is refused (exit 2).
TEST(GangueShape, RulerSetsTheScaleAndConflictsAreRefused) {
  const fs::path dir =
      fs::temp_directory_path() / ("gangue_shape_ruler_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  shape::RulerSceneSettings rs;
  rs.angle_deg = 15;
  write_ruler_scene(dir / "ruler.png", rs);
  const fs::path log = dir / "log.txt";
  const fs::path out = dir / "out";
  ASSERT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "ruler.png").string(), "--ruler", "1",
                            "--bed", "separate", "--out", out.string(), "-q"},
                           log)),
            0)
      << slurp(log);
  const auto photo = nlohmann::json::parse(slurp(out / "report.json")).at("photos").at(0);
  EXPECT_EQ(photo.at("scale_source"), "ruler");
  const double mm_per_px = photo.at("mm_per_px").get<double>();
  const double u = photo.at("mm_per_px_uncertainty").get<double>();
  EXPECT_NEAR(mm_per_px, 0.125, 0.02 * 0.125);
  EXPECT_GT(u, 0);
  EXPECT_LE(std::abs(mm_per_px - 0.125), u);
  EXPECT_EQ(photo.at("ruler").at("strip_px").size(), 4u);
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--mm-per-px", "0.2"},
                                                std::vector<std::string>{"--marker", "disc:25"}}) {
    std::ofstream(log, std::ios::trunc).close();
    std::vector<std::string> args = {GANGUE_BIN, "shape", (dir / "ruler.png").string(), "--ruler",
                                     "1",        "--out", (dir / "out2").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(wait_for(spawn(args, log)), 2);
    EXPECT_NE(slurp(log).find("give one of them"), std::string::npos) << slurp(log);
  }
  EXPECT_FALSE(fs::exists(dir / "out2"));
  fs::remove_all(dir);
}

// `gangue shape --card MM|gsa`: a bad value, or a card with another scale, is refused naming
// --card, before anything is written (exit 2); a photo without a card is a problem of that
// photo, not a made-up scale.
TEST(GangueShape, CardArgumentsAreChecked) {
  const fs::path dir =
      fs::temp_directory_path() / ("gangue_shape_card_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  shape::RulerSceneSettings rs;
  rs.draw_ruler = false;
  write_ruler_scene(dir / "grains.png", rs);
  const fs::path log = dir / "log.txt";
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--card", "ten"}, std::vector<std::string>{"--card", "-10"},
        std::vector<std::string>{"--card", "gsa", "--ruler", "1"},
        std::vector<std::string>{"--card", "10", "--mm-per-px", "0.2"}}) {
    std::ofstream(log, std::ios::trunc).close();
    std::vector<std::string> args = {GANGUE_BIN, "shape", (dir / "grains.png").string(), "--out",
                                     (dir / "out").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(wait_for(spawn(args, log)), 2) << extra[1];
    EXPECT_NE(slurp(log).find("--card"), std::string::npos) << slurp(log);
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::ofstream(log, std::ios::trunc).close();
  ASSERT_EQ(wait_for(spawn({GANGUE_BIN, "shape", (dir / "grains.png").string(), "--card", "gsa",
                            "--bed", "separate", "--out", (dir / "out3").string(), "-q"},
                           log)),
            0)
      << slurp(log);
  const auto report = nlohmann::json::parse(slurp(dir / "out3" / "report.json"));
  EXPECT_EQ(report.at("photos").at(0).at("scale_source"), "none");
  EXPECT_NE(report.at("problems").dump().find("no bar of light and dark blocks"), std::string::npos)
      << report.at("problems").dump();
  fs::remove_all(dir);
}

// --set reaches both segmenters; an unknown key, a key the chosen bed never uses and a bad
// value are refused before anything is written, naming the key.
TEST(GangueShape, EverySegmenterSettingIsSettableAndChecked) {
  const fs::path dir =
      fs::temp_directory_path() / ("gangue_shape_set_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_pgm(dir / "grains.pgm", 640, 400,
            {{110, 110, 50, 50, 0},
             {330, 120, 70, 38, 0.4},
             {500, 260, 60, 30, -0.7},
             {220, 300, 55, 35, 1.2}});
  const fs::path log = dir / "log.txt";
  auto run = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = {
        GANGUE_BIN, "shape", (dir / "grains.pgm").string(), "--out", (dir / out).string(), "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::ofstream(log, std::ios::trunc).close();
    return wait_for(spawn(args, log));
  };
  auto rows = [&](const std::string& out) {
    const std::string csv = slurp(dir / out / "particles.csv");
    return static_cast<int>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  };
  ASSERT_EQ(run({}, "a"), 0) << slurp(log);
  EXPECT_EQ(rows("a"), 4);
  // Areas 7854, 8357, 5655 and 6047 px^2: min_area_px = 7000 keeps two.
  ASSERT_EQ(run({"--set", "segment.min_area_px=7000"}, "b"), 0) << slurp(log);
  EXPECT_EQ(rows("b"), 2);
  // The packed-bed segmenter's keys are accepted when it may run.
  ASSERT_EQ(run({"--bed", "packed", "--set", "segment.packed.min_area_px=7000"}, "c"), 0)
      << slurp(log);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "c" / "report.json"))["photos"][0]["bed"]["kind"],
            "packed");
  for (const auto& [extra, expect] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--set", "segment.min_aera_px=10"}, "unknown setting 'segment.min_aera_px'"},
           {{"--bed", "separate", "--set", "segment.packed.min_area_px=10"},
            "segment.packed.min_area_px is not used"},
           {{"--bed", "packed", "--set", "segment.min_area_px=10"},
            "segment.min_area_px is not used"},
           {{"--set", "segment.packed.min_area_px=-1"}, "min_area_px"},
           {{"--set", "segment.split_touching=maybe"}, "segment.split_touching = 'maybe'"},
           {{"--bed", "gravel"}, "gravel"}}) {
    EXPECT_EQ(run(extra, "bad"), 2) << expect;  // bad input (README "Exit codes")
    EXPECT_NE(slurp(log).find(expect), std::string::npos) << slurp(log);
    EXPECT_FALSE(fs::exists(dir / "bad")) << expect;
  }
  fs::remove_all(dir);
}

/// Rows of a CSV file with a header line, as name -> value (no quoted commas).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    return out;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < head.size() && k < f.size(); ++k) row[head[k]] = f[k];
    rows.push_back(std::move(row));
  }
  return rows;
}

// The shipped renders (samples/photos/renders, bench/render_sample_photos.cpp) with their disc
// marker: every photo is scaled by the marker (0.3 mm/px rendered), every one of the five
// classes is found in mm size classes, and each rendered parametric particle, found at its
// rendered plan centroid, is recognised as its class with its rendered dimensions.
TEST(GangueShape, ShippedRendersGiveEveryClassInMillimetres) {
  const fs::path renders = fs::path(GANGUE_SOURCE_DIR) / "samples" / "photos" / "renders";
  const fs::path dir =
      fs::temp_directory_path() / ("gangue_shape_renders_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path log = dir.string() + ".log";
  ASSERT_EQ(wait_for(spawn({GANGUE_BIN, "shape", renders.string(), "--marker", "disc:25", "--out",
                            dir.string(), "--quiet"},
                           log)),
            0)
      << slurp(log);
  const auto rep = nlohmann::json::parse(slurp(dir / "report.json"));
  ASSERT_EQ(rep.at("photos").size(), 4u);
  for (const auto& ph : rep.at("photos")) {
    EXPECT_EQ(ph.at("scale_source"), "marker") << ph.at("photo");
    EXPECT_NEAR(ph.at("mm_per_px").get<double>(), 0.3, 0.003) << ph.at("photo");
    EXPECT_TRUE(ph.contains("side_view")) << ph.at("photo");
  }
  const auto found = read_csv(dir / "particles.csv");
  std::set<std::string> classes;
  for (const auto& f : found) {
    classes.insert(f.at("class"));
    EXPECT_TRUE(f.at("size_class") == "10-20 mm" || f.at("size_class") == "20-30 mm" ||
                f.at("size_class") == "30-40 mm")
        << f.at("photo") << " particle " << f.at("id") << ": " << f.at("size_class");
    EXPECT_EQ(f.at("thickness_source"), "side view");
  }
  EXPECT_EQ(classes, (std::set<std::string>{"cone", "cylinder", "ellipsoid", "prism", "sheet"}));
  std::map<std::string, int> n_rendered, n_recognised;
  for (const auto& t : read_csv(renders / "render_truth.csv")) {
    const std::string& cls = t.at("rendered");
    if (cls.rfind("mesh:", 0) == 0) continue;  // scanned stones have no class to recover
    ++n_rendered[cls];
    for (const auto& f : found) {
      if (f.at("photo") != t.at("photo") ||
          std::hypot(std::stod(f.at("centroid_x_px")) - std::stod(t.at("centroid_x_px")),
                     std::stod(f.at("centroid_y_px")) - std::stod(t.at("centroid_y_px"))) >= 2)
        continue;
      if (f.at("class") == cls) ++n_recognised[cls];
      // Dimensions within 3 % of the rendered bounding box; not a cone's L and I: its plan
      // triangle's minimum Feret width is its shortest altitude, ~6 % below the base width.
      const std::vector<std::string> dims = cls == "cone"
                                                ? std::vector<std::string>{"S_mm"}
                                                : std::vector<std::string>{"L_mm", "I_mm", "S_mm"};
      for (const std::string& d : dims)
        EXPECT_NEAR(std::stod(f.at(d)), std::stod(t.at(d)), 0.03 * std::stod(t.at(d)))
            << t.at("photo") << " " << cls << " at x " << t.at("centroid_x_px") << ": " << d;
    }
  }
  ASSERT_EQ(n_rendered.size(), 5u);
  for (const auto& [cls, n] : n_rendered) {
    EXPECT_GE(n, 6) << cls;
    EXPECT_GE(n_recognised[cls], n - 1) << cls << ": " << n_recognised[cls] << " of " << n;
  }

  // Issue 12: the library keeps up to 3 representatives per cell, each with its Fourier-rebuilt
  // plan outline and its side silhouette, and gangue clump lofts each into a template whose
  // surface has the particle's measured dimensions; templates.json gives a cell all of them,
  // weighted.
  const auto lib = nlohmann::json::parse(slurp(dir / "library.json"));
  const fs::path clump = dir / "clump";
  ASSERT_EQ(wait_for(spawn({GANGUE_BIN, "clump", "--library", (dir / "library.json").string(), "-n",
                            "6", "--no-metrics", "--out", clump.string(), "--quiet"},
                           log)),
            0)
      << slurp(log);
  const auto tlib = nlohmann::json::parse(slurp(clump / "templates.json"));
  ASSERT_EQ(tlib.at("cells").size(), lib.at("classes").size());
  for (std::size_t c = 0; c < lib.at("classes").size(); ++c) {
    const auto& cell = lib["classes"][c];
    const auto& reps = cell.at("representatives");
    const std::string name =
        cell.at("size_class").get<std::string>() + " " + cell.at("shape").get<std::string>();
    ASSERT_GE(reps.size(), 1u) << name;
    EXPECT_LE(reps.size(), std::min<std::size_t>(3, cell.at("count").get<std::size_t>())) << name;
    const auto& tcell = tlib["cells"][c];
    ASSERT_EQ(tcell.at("templates").size(), reps.size()) << name;
    double weights = 0;
    for (std::size_t r = 0; r < reps.size(); ++r) {
      EXPECT_EQ(reps[r].at("side_mm").size(), 64u) << name;
      EXPECT_GE(reps[r].at("harmonics").get<int>(), 2) << name;
      const auto& te = tcell["templates"][r];
      weights += te.at("weight").get<double>();
      EXPECT_EQ(te.at("source").at("kind"), "outline") << name;
      EXPECT_EQ(te.at("source").at("photo"), reps[r].at("photo")) << name;
      EXPECT_EQ(te.at("source").at("particle_id"), reps[r].at("particle_id")) << name;
      EXPECT_EQ(te.at("source").at("harmonics"), reps[r].at("harmonics")) << name;
      const auto t = nlohmann::json::parse(slurp(clump / te.at("file").get<std::string>()));
      EXPECT_EQ(t.at("source").at("particle_id"), reps[r].at("particle_id")) << name;
      // The lofted surface has the particle's L, I and S (its bounding box; a cone's I is its
      // plan's base width, above the minimum Feret width measured).
      const auto& d = t.at("source").at("dimensions_LIS_m");
      const double tol = cell.at("shape") == "cone" ? 0.10 : 0.05;
      for (const auto& [k, key] :
           {std::pair{0, "L_mm"}, std::pair{1, "I_mm"}, std::pair{2, "S_mm"}})
        EXPECT_NEAR(d.at(k).get<double>() * 1e3, reps[r].at(key).get<double>(),
                    tol * reps[r].at(key).get<double>())
            << name << " representative " << r << " " << key;
    }
    EXPECT_NEAR(weights, 1.0, 1e-9) << name;
  }
  fs::remove_all(dir);
  fs::remove(log);
}

}  // namespace

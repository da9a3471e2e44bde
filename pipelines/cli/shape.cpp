// gangue shape PHOTOS_OR_DIRS...: particle photographs -> outlines, descriptors, indices,
// shape classes -> particles.csv, library.json, overlays/ (shape/README.md).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "pipelines/cli/commands.hpp"
#include "pipelines/common/output.hpp"
#include "shape/classify.hpp"
#include "shape/image.hpp"
#include "shape/library.hpp"
#include "shape/measure.hpp"
#include "shape/overlay.hpp"
#include "shape/scale.hpp"
#include "shape/segment.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

struct ShapeArgs {
  std::vector<std::string> inputs;
  double mm_per_px = 0;
  std::string sieve_mm = "0,10,20,30,40";
  std::string thickness_csv;
  std::string threshold = "otsu";
  std::string bed = "plain";
  std::string marker;  ///< "disc:D_MM" / "square:S_MM": a known-size object in every photo
  CommonOptions common;
  bool quiet = false;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool is_image_name(const fs::path& p) {
  static const char* kExt[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp"};
  const std::string e = lower(p.extension().string());
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* k) { return e == k; });
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Plan photo stem -> its pairing key ("a_plan" and "a" both pair with "a_side").
std::string pair_key(const fs::path& p) {
  std::string stem = p.stem().string();
  for (const char* suf : {"_plan", "_side"})
    if (ends_with(lower(stem), suf)) stem = stem.substr(0, stem.size() - 5);
  return p.parent_path().string() + "/" + stem;
}

// Applies --set segment.<field>=value overrides. Unknown keys are errors (STYLE.md 5).
void apply_overrides(const std::vector<std::string>& sets, shape::SegmentSettings& s) {
  const std::map<std::string, std::function<void(double)>> num = {
      {"segment.adaptive_block_px", [&](double v) { s.adaptive_block_px = static_cast<int>(v); }},
      {"segment.adaptive_offset", [&](double v) { s.adaptive_offset = v; }},
      {"segment.lightness_weight", [&](double v) { s.lightness_weight = v; }},
      {"segment.opening_radius_px", [&](double v) { s.opening_radius_px = static_cast<int>(v); }},
      {"segment.min_area_px", [&](double v) { s.min_area_px = v; }},
      {"segment.support_rim_px", [&](double v) { s.support_rim_px = static_cast<int>(v); }},
      {"segment.split_neck_ratio", [&](double v) { s.split_neck_ratio = v; }},
      {"segment.smoothing_sigma_px", [&](double v) { s.smoothing_sigma_px = v; }},
      {"segment.flatten_lighting", [&](double v) { s.flatten_lighting = v != 0; }},
      {"segment.remove_border", [&](double v) { s.remove_border = v != 0; }},
      {"segment.split_touching", [&](double v) { s.split_touching = v != 0; }},
  };
  for (const std::string& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--set '" + kv + "': expected key=value");
    const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
    const auto it = num.find(key);
    if (it == num.end()) {
      std::string known;
      for (const auto& [k, f] : num) known += " " + k;
      throw std::invalid_argument("--set: unknown key '" + key + "'; known keys:" + known);
    }
    double v = 0;
    if (val == "true")
      v = 1;
    else if (val == "false")
      v = 0;
    else {
      try {
        std::size_t used = 0;
        v = std::stod(val, &used);
        if (used != val.size()) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw std::invalid_argument("--set " + key + ": '" + val + "' is not a number");
      }
    }
    it->second(v);
  }
  shape::validate(s);
}

// thickness CSV: photo,id,thickness_mm (photo = file name or stem). Key "stem#id" -> mm.
std::map<std::string, double> read_thickness_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the thickness file");
  std::map<std::string, double> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || (n == 1 && line.find("thickness") != std::string::npos)) continue;
    std::stringstream ss(line);
    std::string photo, id, t;
    std::getline(ss, photo, ',');
    std::getline(ss, id, ',');
    std::getline(ss, t, ',');
    try {
      const double v = std::stod(t);
      if (!(v > 0)) throw std::invalid_argument("");
      out[fs::path(photo).stem().string() + "#" + std::to_string(std::stoi(id))] = v;
    } catch (const std::exception&) {
      throw std::invalid_argument(
          file.string() + ":" + std::to_string(n) +
          ": expected photo,id,thickness_mm with a positive thickness, got '" + line + "'");
    }
  }
  return out;
}

struct Row {
  std::string photo;
  int id = 0;
  double mm_per_px = 0;  // 0 = unscaled
  shape::ParticleMeasurement m;
  shape::Classification cls;
  std::string thickness_source;  // "", "side view", "thickness csv"
  double side_rectangularity = NAN;
  bool was_split = false;
  Eigen::Vector2d centroid_px{0, 0};
  int size_class = -2;
  shape::Outline outline_px;
};

std::string fmt(double v, int prec = 4) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o << std::setprecision(prec) << std::defaultfloat << v;
  return o.str();
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void write_particles_csv(std::ostream& o, const std::vector<Row>& rows,
                         const shape::SieveClasses& sieve) {
  o << "photo,id,size_class,mm_per_px,area_mm2,d_eq_mm,L_mm,I_mm,S_mm,feret_max_mm,feret_min_mm,"
       "perimeter_mm,area_px,d_eq_px,L_px,I_px,elongation_I_L,flatness_S_I,zingg,circularity,"
       "solidity,convexity,rectangularity,roundness,n_corners,angularity,circle_ratio,"
       "cfd_m1,cfd_m2,cfd_m3,cfd_p2,rfd_D2,rfd_D3,rfd_D4,rfd_D8plus,efd_d1_minor_major,"
       "class,confidence,cannot_tell_apart,thickness_source,was_split,centroid_x_px,centroid_y_"
       "px\n";
  for (const Row& r : rows) {
    const shape::ShapeIndices& px = r.m.indices_px;
    const bool sc = r.mm_per_px > 0;
    const shape::ShapeIndices mm = shape::to_metres(px, sc ? r.mm_per_px * 1e-3 : NAN);
    auto L = [&](double m) { return sc ? fmt(m * 1e3, 5) : std::string(); };
    std::string ctap;
    for (shape::ShapeClass c : r.cls.cannot_tell_apart) {
      if (!ctap.empty()) ctap += '|';
      ctap += shape::to_string(c);  // appended, not "a" + b: GCC 12 -Wrestrict false alarm
    }
    o << csv_quote(r.photo) << ',' << r.id << ',' << csv_quote(sieve.name(r.size_class)) << ','
      << (sc ? fmt(r.mm_per_px, 6) : "") << ',' << (sc ? fmt(mm.area * 1e6, 6) : "") << ','
      << L(mm.equivalent_diameter) << ',' << L(mm.length) << ',' << L(mm.width) << ','
      << L(mm.thickness) << ',' << L(mm.feret_max) << ',' << L(mm.feret_min) << ','
      << L(mm.perimeter) << ',' << fmt(px.area, 7) << ',' << fmt(px.equivalent_diameter, 6) << ','
      << fmt(px.length, 6) << ',' << fmt(px.width, 6) << ',' << fmt(px.elongation) << ','
      << fmt(px.flatness) << ',' << shape::to_string(px.zingg) << ',' << fmt(px.circularity) << ','
      << fmt(px.solidity) << ',' << fmt(px.convexity) << ',' << fmt(px.rectangularity) << ','
      << fmt(px.roundness) << ',' << px.n_corners << ',' << fmt(px.angularity) << ','
      << fmt(px.circle_ratio) << ',' << fmt(r.m.complex.minus(1)) << ','
      << fmt(r.m.complex.minus(2)) << ',' << fmt(r.m.complex.minus(3)) << ','
      << fmt(r.m.complex.plus(2)) << ',' << fmt(r.m.radial.d[2]) << ',' << fmt(r.m.radial.d[3])
      << ',' << fmt(r.m.radial.d[4]) << ',' << fmt(r.m.radial.roughness()) << ','
      << fmt(r.m.elliptic.first_minor_major) << ',' << shape::to_string(r.cls.shape) << ','
      << fmt(r.cls.confidence, 3) << ',' << ctap << ',' << r.thickness_source << ','
      << (r.was_split ? 1 : 0) << ',' << fmt(r.centroid_px.x(), 6) << ','
      << fmt(r.centroid_px.y(), 6) << '\n';
  }
}

void run_shape(const ShapeArgs& a) {
  // Check everything that can be checked before writing anything.
  shape::SegmentSettings seg;
  if (a.threshold == "adaptive")
    seg.threshold = shape::ThresholdMethod::kAdaptive;
  else if (a.threshold != "otsu")
    throw std::invalid_argument("--threshold '" + a.threshold + "': expected otsu or adaptive");
  apply_overrides(a.common.set, seg);
  if (a.bed != "plain" && a.bed != "packed")
    throw std::invalid_argument("--bed '" + a.bed + "': expected plain or packed");
  const shape::SieveClasses sieve = shape::parse_sieve_mm(a.sieve_mm);
  if (a.mm_per_px < 0 || !std::isfinite(a.mm_per_px))
    throw std::invalid_argument("--mm-per-px " + std::to_string(a.mm_per_px) + ": must be > 0");
  std::optional<shape::ScaleMarker> marker;
  if (!a.marker.empty()) {
    if (a.mm_per_px > 0)
      throw std::invalid_argument("--marker " + a.marker + " and --mm-per-px " +
                                  std::to_string(a.mm_per_px) +
                                  ": give one of them (the marker sets each photo's scale)");
    try {
      marker = shape::parse_scale_marker(a.marker);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--marker: ") + e.what());
    }
  }
  std::map<std::string, double> thickness;
  if (!a.thickness_csv.empty()) thickness = read_thickness_csv(a.thickness_csv);

  std::vector<fs::path> photos;
  std::vector<std::string> problems;
  auto problem = [&](const std::string& msg) {
    std::cerr << "gangue shape: " << msg << "\n";
    problems.push_back(msg);
  };
  for (const std::string& in : a.inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(in, ec))
        if (e.is_regular_file() && is_image_name(e.path()) &&
            lower(e.path().stem().string()).find("_mask") == std::string::npos)
          found.push_back(e.path());
      std::sort(found.begin(), found.end());
      if (found.empty()) problem(in + ": folder holds no image files (png, jpg, tif, bmp)");
      photos.insert(photos.end(), found.begin(), found.end());
    } else if (fs::exists(in, ec)) {
      photos.emplace_back(in);
    } else {
      problem(in + ": no such file or folder; skipped");
    }
  }
  // Side views pair with the plan photo of the same key.
  std::map<std::string, fs::path> side_of;
  std::vector<fs::path> plans;
  for (const fs::path& p : photos)
    if (ends_with(lower(p.stem().string()), "_side"))
      side_of[pair_key(p)] = p;
    else
      plans.push_back(p);

  if (plans.empty()) {
    std::string why;
    for (const std::string& p : problems) why += "; " + p;
    throw std::invalid_argument("no photographs to process" + why +
                                "; expected image files (png, jpg, tif, bmp) or folders of them");
  }
  // An occupied results folder is refused now, before any work; the folder itself is created
  // only once a photo has been processed, so a run in which every photo fails leaves nothing.
  if (fs::exists(a.common.out)) prepare_output_dir(a.common.out, a.common.force);
  bool out_ready = false;
  auto make_out = [&] {
    if (out_ready) return;
    prepare_output_dir(a.common.out, a.common.force);
    fs::create_directories(a.common.out / "overlays");
    out_ready = true;
  };

  std::vector<Row> rows;
  nlohmann::json photo_report = nlohmann::json::array();
  int n_ok = 0;
  for (const fs::path& photo : plans) {
    nlohmann::json pr;
    pr["photo"] = photo.string();
    try {
      const shape::Image img = shape::read_image(photo);
      shape::Segmentation s =
          a.bed == "packed" ? shape::segment_packed(img) : shape::segment(img, seg);
      double mmpx = a.mm_per_px;
      std::vector<shape::OverlayItem> items;
      if (marker) {
        // The marker is not a particle: it sets the scale and leaves the particle list.
        std::vector<shape::Outline> outlines;
        for (const auto& p : s.particles) outlines.push_back(p.outline_px);
        try {
          const shape::MarkerMatch m = shape::find_scale_marker(outlines, *marker);
          const shape::DetectedParticle& mp = s.particles[static_cast<std::size_t>(m.index)];
          mmpx = m.mm_per_px;
          pr["marker"] = {{"id", mp.id},
                          {"likeness", m.score},
                          {"next_best_likeness", m.runner_up},
                          {"mm_per_px", m.mm_per_px}};
          items.push_back({mp.outline_px, mp.id, "scale marker", 5});
          s.particles.erase(s.particles.begin() + m.index);
        } catch (const std::invalid_argument& e) {
          problem(photo.string() + ": --marker " + a.marker + ": " + e.what() +
                  "; the photo's scale falls back to its .scale file, if any");
        }
      }
      if (!(mmpx > 0)) mmpx = shape::read_scale_sidecar(photo).value_or(0.0);
      if (!(mmpx > 0))
        problem(photo.string() + ": no scale (give --mm-per-px or a " + photo.stem().string() +
                ".scale file with 'mm_per_px = X'); sizes in px only, size class 'unscaled'");
      if (s.particles.empty()) problem(photo.string() + ": no particles found");
      // Side view, if any.
      std::vector<shape::SideView> side;
      std::vector<int> pairing;
      if (auto it = side_of.find(pair_key(photo)); it != side_of.end()) {
        try {
          const shape::Segmentation ss =
              shape::segment(shape::read_image(it->second), shape::side_view_settings(seg));
          std::vector<double> px, sx;
          for (const auto& p : s.particles) px.push_back(p.centroid_px.x());
          for (const auto& p : ss.particles) {
            side.push_back(shape::measure_side_view(p.outline_px));
            sx.push_back(side.back().centroid_x_px);
          }
          pairing = shape::pair_by_x_order(px, sx);
          pr["side_view"] = it->second.string();
        } catch (const std::exception& e) {
          problem(it->second.string() + ": side view not used: " + e.what());
          side.clear();
          pairing.clear();
        }
      }
      for (std::size_t k = 0; k < s.particles.size(); ++k) {
        const shape::DetectedParticle& p = s.particles[k];
        Row r;
        r.photo = photo.filename().string();
        r.id = p.id;
        r.mm_per_px = mmpx;
        r.was_split = p.was_split;
        r.centroid_px = p.centroid_px;
        r.outline_px = p.outline_px;
        double t_px = 0;
        if (!pairing.empty()) {
          t_px = side[pairing[k]].height_px;
          r.side_rectangularity = side[pairing[k]].rectangularity;
          r.thickness_source = "side view";
        } else if (auto t = thickness.find(photo.stem().string() + "#" + std::to_string(p.id));
                   t != thickness.end()) {
          if (mmpx > 0) {
            t_px = t->second / mmpx;
            r.thickness_source = "thickness csv";
          } else {
            problem(photo.string() + ": thickness of particle " + std::to_string(p.id) +
                    " ignored: the photo has no scale");
          }
        }
        r.m = shape::measure_particle(p, t_px);
        shape::ClassifierInput ci;
        ci.elongation = r.m.indices_px.elongation;
        ci.rectangularity = r.m.indices_px.rectangularity;
        ci.flatness = r.m.indices_px.flatness;
        ci.side_rectangularity = r.side_rectangularity;
        r.cls = shape::classify(ci);
        r.size_class = mmpx > 0 ? sieve.index_of(r.m.indices_px.width * mmpx * 1e-3) : -2;
        items.push_back(
            {p.outline_px, p.id,
             shape::to_string(r.cls.shape) + (r.cls.cannot_tell_apart.empty() ? "" : "?"),
             static_cast<int>(r.cls.shape)});
        rows.push_back(std::move(r));
      }
      std::ostringstream title;
      title << photo.filename().string() << ": " << s.particles.size() << " particles";
      if (mmpx > 0) title << ", " << mmpx << " mm/px";
      const shape::Image ov = shape::draw_overlay(img, items, title.str());
      const std::vector<std::uint8_t> png = shape::encode_png(ov);
      make_out();
      write_file_atomic(a.common.out / "overlays" / (photo.stem().string() + ".png"),
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      pr["status"] = "ok";
      pr["particles"] = s.particles.size();
      pr["mm_per_px"] = mmpx > 0 ? nlohmann::json(mmpx) : nlohmann::json(nullptr);
      pr["removed_touching_border"] = s.n_removed_border;
      pr["removed_specks"] = s.n_removed_small;
      pr["split_touching"] = s.n_split;
      pr["board_found"] = s.board_found;
      pr["threshold"] = s.threshold;
      ++n_ok;
    } catch (const std::exception& e) {
      problem(photo.string() + ": skipped: " + e.what());
      pr["status"] = "error";
      pr["error"] = e.what();
    }
    photo_report.push_back(pr);
  }

  if (n_ok == 0) {
    std::string why;
    for (const std::string& p : problems) why += "; " + p;
    throw std::runtime_error("no photo could be processed" + why + "; nothing written");
  }
  make_out();
  AtomicFile csv(a.common.out / "particles.csv");
  write_particles_csv(csv.stream(), rows, sieve);
  csv.commit();

  std::vector<shape::LibraryParticle> lps;
  for (const Row& r : rows) {
    shape::LibraryParticle lp;
    lp.size_class = r.size_class;
    lp.shape = r.cls.shape;
    const double k = r.mm_per_px > 0 ? r.mm_per_px * 1e-3 : NAN;
    const shape::ShapeIndices& px = r.m.indices_px;
    lp.length_m = px.length * k;
    lp.width_m = px.width * k;
    lp.thickness_m = px.thickness * k;
    lp.elongation = px.elongation;
    lp.flatness = px.flatness;
    lp.circularity = px.circularity;
    lp.solidity = px.solidity;
    lp.roundness = px.roundness;
    lp.angularity = px.angularity;
    lp.rectangularity = px.rectangularity;
    if (r.mm_per_px > 0) lp.outline_m = r.outline_px * k;
    lps.push_back(std::move(lp));
  }
  shape::Library lib = shape::build_library(lps, sieve);
  for (const auto& p : problems) lib.notes.push_back(p);
  write_file_atomic(a.common.out / "library.json", shape::library_to_json(lib));

  nlohmann::json rep;
  rep["photos"] = photo_report;
  rep["photos_ok"] = n_ok;
  rep["photos_failed"] = static_cast<int>(plans.size()) - n_ok;
  rep["particles"] = rows.size();
  rep["problems"] = problems;
  write_file_atomic(a.common.out / "report.json", rep.dump(2) + "\n");
  if (!a.quiet) {
    std::cout << "gangue shape: " << rows.size() << " particles from " << n_ok << " of "
              << plans.size() << " photos";
    if (!problems.empty()) std::cout << " (" << problems.size() << " problems, see report.json)";
    std::cout << "; results in " << a.common.out.string() << "\n";
    std::cout << "shape ratio (ellipsoid : cone : sheet : prism : cylinder) = ";
    for (int k = 0; k < shape::kNumShapeClasses; ++k)
      std::cout << (k ? " : " : "") << fmt(lib.shape_ratio[k] * 10, 3);
    std::cout << "\n";
  }
}

}  // namespace

void register_shape_command(CLI::App& app) {
  auto args = std::make_shared<ShapeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "shape", "particle photographs -> outlines, Fourier descriptors, shape classes, library");
  cmd->add_option("photos", args->inputs,
                  "photos or folders (NAME_side.EXT is the side view of NAME.EXT / NAME_plan.EXT)")
      ->required();
  cmd->add_option("--mm-per-px", args->mm_per_px,
                  "scale for every photo [mm/px] (else a NAME.scale sidecar: mm_per_px = X)");
  cmd->add_option("--marker", args->marker,
                  "a known-size object in every photo sets its scale: disc:DIAMETER_MM or "
                  "square:SIDE_MM (e.g. a 2-euro coin: disc:25.75); it is not counted as a particle");
  cmd->add_option("--sieve-mm", args->sieve_mm, "sieve class edges [mm]")->capture_default_str();
  cmd->add_option("--thickness", args->thickness_csv,
                  "CSV photo,id,thickness_mm (third dimension S)");
  cmd->add_option("--threshold", args->threshold, "otsu or adaptive")->capture_default_str();
  cmd->add_option("--bed", args->bed,
                  "plain (particles apart on a background) or packed (touching grains in a "
                  "matrix, no background)")
      ->capture_default_str();
  add_common_options(*cmd, args->common, "out/shape");
  cmd->add_flag("-q,--quiet", args->quiet, "no summary output");
  cmd->callback([args] { run_shape(*args); });
}

}  // namespace pipelines

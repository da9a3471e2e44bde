// gangue shape PHOTOS_OR_DIRS...: particle photographs -> outlines, descriptors, indices,
// shape classes -> particles.csv, library.json, overlays/, labels/ (shape/README.md). The
// per-photo work is shape::process_photo(); this file parses, writes and reports.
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
#include "shape/image.hpp"
#include "shape/library.hpp"
#include "shape/photo_pipeline.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

struct ShapeArgs {
  std::vector<std::string> inputs;
  double mm_per_px = 0;
  std::string sieve_mm = "0,10,20,30,40";
  std::string thickness_csv;
  std::string threshold = "otsu";
  std::string bed = "auto";
  std::string marker;   ///< "disc:D_MM" / "square:S_MM": a known-size object in every photo
  double ruler_mm = 0;  ///< finest graduation of a ruler in every photo [mm]; 0 = none
  std::string card;     ///< a scale card in every photo: "gsa" or its bar's block length [mm]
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

std::string fmt_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// --threshold, --bed, --mm-per-px, --marker, --ruler, then every --set key=value (shape::
// set_photo_setting: segment.*, segment.packed.*, bed); unknown and unused keys are errors
// (STYLE.md 5).
shape::PhotoSettings photo_settings(const ShapeArgs& a, bool has_side_views) {
  shape::PhotoSettings st;
  if (a.threshold == "adaptive")
    st.segment.threshold = shape::ThresholdMethod::kAdaptive;
  else if (a.threshold != "otsu")
    throw std::invalid_argument("--threshold '" + a.threshold + "': expected otsu or adaptive");
  try {
    st.bed = shape::bed_kind_from_string(a.bed);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--bed: ") + e.what());
  }
  if (a.mm_per_px < 0 || !std::isfinite(a.mm_per_px))
    throw std::invalid_argument("--mm-per-px " + std::to_string(a.mm_per_px) + ": must be > 0");
  st.mm_per_px = a.mm_per_px;
  if (!a.marker.empty()) {
    if (a.mm_per_px > 0)
      throw std::invalid_argument("--marker " + a.marker + " and --mm-per-px " +
                                  std::to_string(a.mm_per_px) +
                                  ": give one of them (the marker sets each photo's scale)");
    try {
      st.marker = shape::parse_scale_marker(a.marker);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--marker: ") + e.what());
    }
  }
  if (a.ruler_mm != 0) {
    if (!(a.ruler_mm > 0) || !std::isfinite(a.ruler_mm))
      throw std::invalid_argument("--ruler " + std::to_string(a.ruler_mm) +
                                  ": the graduation spacing must be > 0 [mm]");
    if (a.mm_per_px > 0)
      throw std::invalid_argument("--ruler " + fmt_number(a.ruler_mm) + " and --mm-per-px " +
                                  fmt_number(a.mm_per_px) +
                                  ": give one of them (the ruler sets each photo's scale)");
    if (!a.marker.empty())
      throw std::invalid_argument("--ruler " + fmt_number(a.ruler_mm) + " and --marker " +
                                  a.marker + ": give one of them (each sets the photo's scale)");
    st.ruler = shape::RulerSettings{};
    st.ruler->graduation_mm = a.ruler_mm;
  }
  if (!a.card.empty()) {
    if (a.ruler_mm != 0 || a.mm_per_px > 0 || !a.marker.empty())
      throw std::invalid_argument("--card " + a.card +
                                  " with --ruler, --marker or --mm-per-px: give one of them "
                                  "(each sets the photo's scale)");
    if (a.card == "gsa") {
      st.ruler = shape::gsa_card_settings();
    } else {
      double mm = 0;
      std::size_t used = 0;
      try {
        mm = std::stod(a.card, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != a.card.size() || !(mm > 0) || !std::isfinite(mm))
        throw std::invalid_argument("--card " + a.card +
                                    ": give gsa or the block length of the card's bar in mm (> 0)");
      st.ruler = shape::RulerSettings{};
      st.ruler->pattern = shape::RulerPattern::kBlocks;
      st.ruler->graduation_mm = mm;
      st.ruler->min_periods = 4;
    }
  }
  std::vector<std::string> keys;
  for (const std::string& kv : a.common.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--set '" + kv + "': expected key=value");
    try {
      shape::set_photo_setting(st, kv.substr(0, eq), kv.substr(eq + 1));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--set: ") + e.what());
    }
    keys.push_back(kv.substr(0, eq));
  }
  try {
    shape::check_settings_used(st, keys, has_side_views);
    shape::validate(st);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--set: ") + e.what());
  }
  return st;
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
  double mm_per_px = 0;  // 0 = unscaled
  int size_class = -2;
  shape::PhotoParticle p;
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
  for (const Row& row : rows) {
    const shape::PhotoParticle& r = row.p;
    const shape::ShapeIndices& px = r.m.indices_px;
    const bool sc = row.mm_per_px > 0;
    const shape::ShapeIndices mm = shape::to_metres(px, sc ? row.mm_per_px * 1e-3 : NAN);
    auto L = [&](double m) { return sc ? fmt(m * 1e3, 5) : std::string(); };
    std::string ctap;
    for (shape::ShapeClass c : r.cls.cannot_tell_apart) {
      if (!ctap.empty()) ctap += '|';
      ctap += shape::to_string(c);  // appended, not "a" + b: GCC 12 -Wrestrict false alarm
    }
    o << csv_quote(row.photo) << ',' << r.id << ',' << csv_quote(sieve.name(row.size_class)) << ','
      << (sc ? fmt(row.mm_per_px, 6) : "") << ',' << (sc ? fmt(mm.area * 1e6, 6) : "") << ','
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

// The photos named on the command line (folders expanded, masks skipped): plan views in
// order; side views (NAME_side.EXT) by pairing key into side_of.
std::vector<fs::path> list_photos(const std::vector<std::string>& inputs,
                                  std::map<std::string, fs::path>& side_of,
                                  const std::function<void(const std::string&)>& problem) {
  std::vector<fs::path> photos;
  for (const std::string& in : inputs) {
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
  std::vector<fs::path> plans;
  for (const fs::path& p : photos)
    if (ends_with(lower(p.stem().string()), "_side"))
      side_of[pair_key(p)] = p;
    else
      plans.push_back(p);
  return plans;
}

// report.json's entry for one processed photo.
void report_photo(nlohmann::json& pr, const shape::PhotoInput& in, const shape::PhotoResult& res,
                  const std::string& stem) {
  if (res.marker)
    pr["marker"] = {{"id", res.marker->index},
                    {"likeness", res.marker->score},
                    {"next_best_likeness", res.marker->runner_up},
                    {"mm_per_px", res.marker->mm_per_px}};
  if (res.ruler) {
    auto corners = [](const shape::Outline& o) {
      nlohmann::json c = nlohmann::json::array();
      for (Eigen::Index i = 0; i < o.rows(); ++i) c.push_back({o(i, 0), o(i, 1)});
      return c;
    };
    const nlohmann::json strip = corners(res.ruler->strip_px);
    nlohmann::json more = nlohmann::json::array();
    for (const shape::Outline& o : res.ruler->more_strips_px) more.push_back(corners(o));
    pr["ruler"] = {{"mm_per_px", res.ruler->mm_per_px},
                   {"mm_per_px_uncertainty", res.ruler->mm_per_px_uncertainty},
                   {"period_px", res.ruler->period_px},
                   {"period_uncertainty_px", res.ruler->period_uncertainty_px},
                   {"ticks", res.ruler->n_periods},
                   {"peak_ratio", res.ruler->peak_ratio},
                   {"phase_rms_rad", res.ruler->phase_rms},
                   {"strip_px", strip},
                   {"more_strips_px", more},
                   {"particles_removed", res.n_removed_ruler}};
    pr["mm_per_px_uncertainty"] = res.ruler->mm_per_px_uncertainty;
  }
  if (res.side_view_used) pr["side_view"] = in.side_view->string();
  pr["status"] = "ok";
  pr["particles"] = res.particles.size();
  pr["mm_per_px"] = res.mm_per_px > 0 ? nlohmann::json(res.mm_per_px) : nlohmann::json(nullptr);
  pr["scale_source"] = shape::to_string(res.scale_source);
  pr["bed"] = {{"kind", shape::to_string(res.bed.kind)},
               {"automatic", res.bed.automatic},
               {"reason", res.bed.reason}};
  if (res.bed.automatic) {
    pr["bed"]["score"] = res.bed.score;
    pr["bed"]["background_spread"] = res.bed.background_spread;
    pr["bed"]["background_texture"] = res.bed.background_texture;
  }
  pr["labels"] = "labels/" + stem + ".png";
  pr["removed_touching_border"] = res.n_removed_border;
  pr["removed_specks"] = res.n_removed_small;
  pr["split_touching"] = res.n_split;
  pr["board_found"] = res.board_found;
  pr["threshold"] = res.threshold;
}

// The library's per-particle records (SI lengths; NaN without a scale).
std::vector<shape::LibraryParticle> library_particles(const std::vector<Row>& rows) {
  std::vector<shape::LibraryParticle> lps;
  for (const Row& row : rows) {
    const shape::PhotoParticle& r = row.p;
    shape::LibraryParticle lp;
    lp.size_class = row.size_class;
    lp.shape = r.cls.shape;
    const double k = row.mm_per_px > 0 ? row.mm_per_px * 1e-3 : NAN;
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
    if (row.mm_per_px > 0) {
      lp.outline_m = r.outline_px * k;
      if (r.side_outline_px.rows() >= 3) lp.side_outline_m = r.side_outline_px * k;
    }
    lp.photo = row.photo;
    lp.id = r.id;
    lps.push_back(std::move(lp));
  }
  return lps;
}

void write_png(const fs::path& file, const std::vector<std::uint8_t>& png) {
  write_file_atomic(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

void run_shape(const ShapeArgs& a) {
  // Check everything that can be checked before writing anything.
  const shape::SieveClasses sieve = shape::parse_sieve_mm(a.sieve_mm);
  std::map<std::string, double> thickness;
  if (!a.thickness_csv.empty()) thickness = read_thickness_csv(a.thickness_csv);
  std::vector<std::string> problems;
  auto problem = [&](const std::string& msg) {
    std::cerr << "gangue shape: " << msg << "\n";
    problems.push_back(msg);
  };
  std::map<std::string, fs::path> side_of;
  const std::vector<fs::path> plans = list_photos(a.inputs, side_of, problem);
  const shape::PhotoSettings settings = photo_settings(a, !side_of.empty());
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
    fs::create_directories(a.common.out / "labels");
    out_ready = true;
  };

  std::vector<Row> rows;
  nlohmann::json photo_report = nlohmann::json::array();
  int n_ok = 0;
  for (const fs::path& photo : plans) {
    nlohmann::json pr;
    pr["photo"] = photo.string();
    try {
      shape::PhotoInput in;
      in.photo = photo;
      if (auto it = side_of.find(pair_key(photo)); it != side_of.end()) in.side_view = it->second;
      const std::string stem = photo.stem().string();
      for (const auto& [key, mm] : thickness)
        if (key.rfind(stem + "#", 0) == 0)
          in.thickness_mm[std::stoi(key.substr(stem.size() + 1))] = mm;
      shape::PhotoResult res = shape::process_photo(in, settings);
      for (const std::string& msg : res.problems) problem(msg);
      make_out();
      write_png(a.common.out / "overlays" / (stem + ".png"), shape::encode_png(res.overlay));
      write_png(a.common.out / "labels" / (stem + ".png"), shape::encode_label_png(res.labels));
      report_photo(pr, in, res, stem);
      for (shape::PhotoParticle& p : res.particles) {
        Row r;
        r.photo = photo.filename().string();
        r.mm_per_px = res.mm_per_px;
        r.size_class =
            res.mm_per_px > 0 ? sieve.index_of(p.m.indices_px.width * res.mm_per_px * 1e-3) : -2;
        r.p = std::move(p);
        rows.push_back(std::move(r));
      }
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

  shape::Library lib = shape::build_library(library_particles(rows), sieve);
  for (const auto& p : problems) lib.notes.push_back(p);
  write_file_atomic(a.common.out / "library.json", core::library_to_json(lib));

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
    std::cout << "shape ratio (";
    for (core::ShapeClass c : core::kShapeClasses)
      std::cout << (c == core::kShapeClasses[0] ? "" : " : ") << core::shape_name(c);
    std::cout << ") = ";
    for (int k = 0; k < core::kNumShapeClasses; ++k)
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
  cmd->add_option(
      "--marker", args->marker,
      "a known-size object in every photo sets its scale: disc:DIAMETER_MM or "
      "square:SIDE_MM (e.g. a 2-euro coin: disc:25.75); it is not counted as a particle");
  cmd->add_option(
      "--ruler", args->ruler_mm,
      "a ruler or folding rule in every photo sets its scale: MM is the spacing of its finest "
      "graduation in mm (1 for mm ticks, 10 for a rule marked in cm); the ruler is not counted "
      "as a particle; not with --mm-per-px or --marker");
  cmd->add_option(
      "--card", args->card,
      "a scale card in every photo sets its scale: gsa (the GSA photo scale card: its CM bar, "
      "the card left out of the particles) or MM, the length of one block of a bar of equal "
      "light and dark blocks with at least 5 light ones (the bar left out); not with --ruler, "
      "--mm-per-px or --marker");
  cmd->add_option("--sieve-mm", args->sieve_mm, "sieve class edges [mm]")->capture_default_str();
  cmd->add_option("--thickness", args->thickness_csv,
                  "CSV photo,id,thickness_mm (third dimension S)");
  cmd->add_option("--threshold", args->threshold, "otsu or adaptive")->capture_default_str();
  cmd->add_option("--bed", args->bed,
                  "auto (detected per photo, shape/bed.hpp), separate (particles apart on a "
                  "background; also 'plain') or packed (touching grains in a matrix)")
      ->capture_default_str();
  add_common_options(*cmd, args->common, "out/shape", "segment.min_area_px=300");
  cmd->add_flag("-q,--quiet", args->quiet, "no summary output");
  cmd->callback([args] { run_shape(*args); });
}

}  // namespace pipelines

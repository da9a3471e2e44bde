#include "shape/scale.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "shape/contour.hpp"

namespace shape {

namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

}  // namespace

std::optional<double> read_scale_sidecar(const std::filesystem::path& photo) {
  namespace fs = std::filesystem;
  for (const fs::path& c : {fs::path(photo.string() + ".scale"),
                            photo.parent_path() / (photo.stem().string() + ".scale")}) {
    std::error_code ec;
    if (!fs::is_regular_file(c, ec)) continue;
    std::ifstream in(c);
    if (!in) throw std::runtime_error(c.string() + ": cannot open the scale file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto eq = text.find('=');
    const std::string key = eq == std::string::npos ? "mm_per_px" : trim(text.substr(0, eq));
    const std::string num = trim(eq == std::string::npos ? text : text.substr(eq + 1));
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(num, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (key != "mm_per_px" || used == 0 || used != num.size() || !std::isfinite(v) || !(v > 0))
      throw std::invalid_argument(c.string() + ": expected 'mm_per_px = <positive number>', got '" +
                                  trim(text).substr(0, 60) + "'");
    return v;
  }
  return std::nullopt;
}

ScaleMarker parse_scale_marker(std::string_view text) {
  const std::string t = trim(std::string(text));
  const auto colon = t.find(':');
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("scale marker '" + std::string(text) + "': " + why +
                                 " (expected disc:DIAMETER_MM or square:SIDE_MM, e.g. disc:24.25)");
  };
  if (colon == std::string::npos) throw bad("no ':'");
  const std::string kind = trim(t.substr(0, colon)), num = trim(t.substr(colon + 1));
  ScaleMarker m;
  if (kind == "disc" || kind == "circle" || kind == "coin")
    m.kind = ScaleMarker::Kind::kDisc;
  else if (kind == "square")
    m.kind = ScaleMarker::Kind::kSquare;
  else
    throw bad("unknown kind '" + kind + "'");
  std::size_t used = 0;
  try {
    m.size_mm = std::stod(num, &used);
  } catch (const std::exception&) {
    throw bad("size '" + num + "' is not a number");
  }
  std::string rest = trim(num.substr(used));
  if (rest == "mm") rest.clear();
  if (!rest.empty()) throw bad("unexpected '" + rest + "' after the size (sizes are in mm)");
  if (!(m.size_mm > 0) || !std::isfinite(m.size_mm)) throw bad("size must be > 0 mm");
  return m;
}

double marker_likeness(const Outline& o, ScaleMarker::Kind kind) {
  if (o.rows() < 3) return 0;
  const double a = area(o);
  if (!(a > 0)) return 0;
  if (kind == ScaleMarker::Kind::kDisc) {
    const double p = perimeter(o);
    const double circ = std::min(1.0, 4 * std::numbers::pi * a / (p * p));
    const Feret f = feret_diameters(o);
    return f.max > 0 ? circ * f.min / f.max : 0;
  }
  const BoundingRect r = min_area_rect(o);
  const double big = std::max(r.length, r.width), small = std::min(r.length, r.width);
  if (!(big > 0)) return 0;
  return std::min(1.0, a / (big * small)) * small / big;
}

MarkerMatch find_scale_marker(const std::vector<Outline>& outlines, const ScaleMarker& marker,
                              double min_score) {
  MarkerMatch m;
  for (std::size_t k = 0; k < outlines.size(); ++k) {
    const double s = marker_likeness(outlines[k], marker.kind);
    if (s > m.score) {
      m.runner_up = m.score;
      m.score = s;
      m.index = static_cast<int>(k);
    } else if (s > m.runner_up) {
      m.runner_up = s;
    }
  }
  const char* kind = marker.kind == ScaleMarker::Kind::kDisc ? "disc" : "square";
  if (m.index < 0 || m.score < min_score) {
    std::ostringstream e;
    e << "no outline looks like the " << kind << " scale marker (best likeness " << m.score
      << ", needs " << min_score << ")";
    throw std::invalid_argument(e.str());
  }
  if (m.runner_up > m.score - 0.01) {
    std::ostringstream e;
    e << "two outlines look like the " << kind << " scale marker (likeness " << m.score << " and "
      << m.runner_up << "); give the scale with --mm-per-px instead";
    throw std::invalid_argument(e.str());
  }
  const double a = area(outlines[m.index]);
  const double size_px =
      marker.kind == ScaleMarker::Kind::kDisc ? std::sqrt(4 * a / std::numbers::pi) : std::sqrt(a);
  m.mm_per_px = marker.size_mm / size_px;
  return m;
}

}  // namespace shape

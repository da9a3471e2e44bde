#include "shape/scale.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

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

}  // namespace shape

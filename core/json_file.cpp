#include "core/json_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace core {

nlohmann::json parse_json(const std::string& text, std::string_view where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string(where) + ": not valid JSON: " + e.what());
  }
}

nlohmann::json read_json_file(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open " + std::string(what));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_json(text.str(), file.string());
}

}  // namespace core

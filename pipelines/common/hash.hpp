#pragma once
/// \file FNV-1a 64-bit content hash: notices that an input changed (stage inputs of
/// `gangue run`, the configuration a checkpoint belongs to). Not cryptographic.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pipelines {

struct Hash {
  std::uint64_t h = 1469598103934665603ULL;
  void add(std::string_view s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
    h = (h ^ 0xff) * 1099511628211ULL;  // separator, so "ab"+"c" != "a"+"bc"
  }
  /// Adds the file name and its bytes. \throws std::runtime_error naming the file.
  void add_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw std::runtime_error(p.string() + ": cannot read (an input of gangue run)");
    std::ostringstream s;
    s << in.rdbuf();
    add(p.filename().string());
    add(s.str());
  }
  /// Every regular file below a folder, in sorted order (or the file itself).
  void add_tree(const std::filesystem::path& p) {
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) add_file(f);
    } else {
      add_file(p);
    }
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
  }
};

}  // namespace pipelines

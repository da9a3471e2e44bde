#include "pipelines/common/config.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/units.hpp"

namespace pipelines {
namespace {

std::string unit_kind(Unit u) { return std::string(core::unit_kind_name(u)); }

std::vector<std::string> split_key(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    parts.emplace_back(key.substr(start, dot == std::string_view::npos ? key.npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool is_index(const std::string& s, std::size_t& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

std::string describe(const toml::node& n) {
  std::ostringstream s;
  if (n.is_string())
    s << '"' << n.as_string()->get() << '"';
  else if (n.is_table())
    s << "(a table)";
  else if (n.is_array())
    s << *n.as_array();
  else if (n.is_floating_point()) {
    // Shortest text that reads back as the same double: 0.3, not toml++'s 0.29999999999999999.
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, n.as_floating_point()->get());
    s << std::string_view(buf, static_cast<std::size_t>(r.ptr - buf));
  } else
    n.visit([&](auto&& v) { s << v; });
  return s.str();
}

void collect_keys(const toml::node& n, const std::string& prefix, std::vector<std::string>& out) {
  if (const toml::table* t = n.as_table()) {
    if (t->empty() && !prefix.empty()) out.push_back(prefix);
    for (auto&& [k, v] : *t)
      collect_keys(v, prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str()),
                   out);
  } else if (const toml::array* a = n.as_array()) {
    bool any_table = false;
    for (std::size_t i = 0; i < a->size(); ++i)
      if ((*a)[i].is_table()) {
        any_table = true;
        collect_keys((*a)[i], prefix + "." + std::to_string(i), out);
      }
    if (!any_table) out.push_back(prefix);
  } else {
    out.push_back(prefix);
  }
}

}  // namespace

double parse_quantity(std::string_view text, Unit unit, std::string_view where) {
  try {
    return core::parse_quantity(text, unit, where);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
}

struct Config::Impl {
  toml::table root;

  const toml::node* find(std::string_view key) const {
    const toml::node* n = &root;
    for (const std::string& part : split_key(key)) {
      if (const toml::table* t = n->as_table()) {
        n = t->get(part);
      } else if (const toml::array* a = n->as_array()) {
        std::size_t i = 0;
        if (!is_index(part, i) || i >= a->size()) return nullptr;
        n = a->get(i);
      } else {
        return nullptr;
      }
      if (!n) return nullptr;
    }
    return n;
  }
};

Config::Config() : impl_(std::make_unique<Impl>()) {}
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;
Config::~Config() = default;

Config Config::load(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string() + ": cannot open the configuration file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse(buf.str(), file.string(), overrides);
}

Config Config::parse(std::string_view text, std::string origin,
                     const std::vector<std::string>& overrides) {
  Config c;
  c.origin_ = std::move(origin);
  try {
    c.impl_->root = toml::parse(text, c.origin_);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << c.origin_ << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": TOML syntax error: " << e.description();
    throw ConfigError(s.str());
  }
  for (const std::string& ov : overrides) {
    const std::size_t eq = ov.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--set '" + ov + "': expected key=value, e.g. walls.platen.velocity=0.05");
    const std::string key = ov.substr(0, eq), value = ov.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      parsed = toml::table{{"v", value}};  // a bare word: a string
    }
    const std::vector<std::string> parts = split_key(key);
    toml::node* n = &c.impl_->root;
    for (std::size_t p = 0; p + 1 < parts.size(); ++p) {
      if (toml::table* t = n->as_table()) {
        if (!t->contains(parts[p])) t->insert(parts[p], toml::table{});
        n = t->get(parts[p]);
      } else if (toml::array* a = n->as_array()) {
        std::size_t i = 0;
        if (!is_index(parts[p], i) || i >= a->size())
          throw ConfigError("--set " + key + ": '" + parts[p] + "' is not an index of the array");
        n = a->get(i);
      } else {
        throw ConfigError("--set " + key + ": '" + parts[p] + "' is not a table");
      }
    }
    toml::node* v = parsed.get("v");
    c.overrides_[key] = ov;
    if (toml::table* t = n->as_table()) {
      t->insert_or_assign(parts.back(), std::move(*v));
    } else if (toml::array* a = n->as_array()) {
      std::size_t i = 0;
      if (!is_index(parts.back(), i) || i >= a->size())
        throw ConfigError("--set " + key + ": not an index of the array");
      a->replace(a->begin() + static_cast<long>(i), std::move(*v));
    } else {
      throw ConfigError("--set " + key + ": the parent is not a table");
    }
  }
  return c;
}

bool Config::has(std::string_view key) const { return impl_->find(key) != nullptr; }

std::string Config::source_of(std::string_view key) const {
  std::string prefix(key);
  while (true) {
    if (auto it = overrides_.find(prefix); it != overrides_.end())
      return "--set '" + it->second + "'";
    const std::size_t dot = prefix.rfind('.');
    if (dot == std::string::npos) return origin_;
    prefix.resize(dot);
  }
}

std::string Config::source_of_table(std::string_view table) const {
  std::string s = source_of(table);
  if (s != origin_) return s;
  const std::string inside = std::string(table) + ".";
  s.clear();
  for (auto it = overrides_.lower_bound(inside);
       it != overrides_.end() && it->first.compare(0, inside.size(), inside) == 0; ++it)
    s += (s.empty() ? "--set '" : ", --set '") + it->second + "'";
  return s.empty() ? origin_ : s;
}

void Config::fail(std::string_view key, std::string_view message) const {
  const toml::node* n = impl_->find(key);
  std::string s = source_of(key) + ": key '" + std::string(key) + "'";
  if (n) s += " = " + describe(*n);
  s += ": " + std::string(message);
  throw ConfigError(s);
}

namespace {
double node_number(const Config& c, const toml::node& n, std::string_view key, Unit unit) {
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  if (n.is_floating_point()) return n.as_floating_point()->get();
  if (n.is_string())
    return pipelines::parse_quantity(n.as_string()->get(), unit,
                                     c.source_of(key) + ": key '" + std::string(key) + "'");
  c.fail(key, std::string("expected ") + unit_kind(unit) +
                  " (a number in SI units or a string with a unit)");
}
}  // namespace

double Config::number(std::string_view key, Unit unit) const {
  const toml::node* n = impl_->find(key);
  if (!n)
    throw ConfigError(source_of(key) + ": missing key '" + std::string(key) + "' (" +
                      unit_kind(unit) + ")");
  used_.insert(std::string(key));
  const double v = node_number(*this, *n, key, unit);
  if (!std::isfinite(v)) fail(key, "must be finite");
  return v;
}

double Config::number_or(std::string_view key, Unit unit, double fallback) const {
  return has(key) ? number(key, unit) : fallback;
}

std::vector<double> Config::numbers(std::string_view key, Unit unit) const {
  const toml::node* n = impl_->find(key);
  if (!n) throw ConfigError(source_of(key) + ": missing key '" + std::string(key) + "'");
  used_.insert(std::string(key));
  const toml::array* a = n->as_array();
  if (!a) fail(key, std::string("expected an array of ") + unit_kind(unit) + " values");
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i)
    out.push_back(node_number(*this, (*a)[i], std::string(key) + "." + std::to_string(i), unit));
  return out;
}

std::array<double, 3> Config::vec3(std::string_view key, Unit unit) const {
  const std::vector<double> v = numbers(key, unit);
  if (v.size() != 3) fail(key, "expected 3 components [x, y, z]");
  return {v[0], v[1], v[2]};
}

std::array<double, 3> Config::vec3_or(std::string_view key, Unit unit,
                                      std::array<double, 3> fallback) const {
  return has(key) ? vec3(key, unit) : fallback;
}

long Config::integer(std::string_view key) const {
  const toml::node* n = impl_->find(key);
  if (!n)
    throw ConfigError(source_of(key) + ": missing key '" + std::string(key) + "' (an integer)");
  used_.insert(std::string(key));
  if (!n->is_integer()) fail(key, "expected an integer");
  return static_cast<long>(n->as_integer()->get());
}

long Config::integer_or(std::string_view key, long fallback) const {
  return has(key) ? integer(key) : fallback;
}

bool Config::boolean_or(std::string_view key, bool fallback) const {
  const toml::node* n = impl_->find(key);
  if (!n) return fallback;
  used_.insert(std::string(key));
  if (!n->is_boolean()) fail(key, "expected true or false");
  return n->as_boolean()->get();
}

std::string Config::string(std::string_view key) const {
  const toml::node* n = impl_->find(key);
  if (!n) throw ConfigError(source_of(key) + ": missing key '" + std::string(key) + "' (a string)");
  used_.insert(std::string(key));
  if (!n->is_string()) fail(key, "expected a string");
  return n->as_string()->get();
}

std::filesystem::path Config::path(std::string_view key) const {
  return relative_to_file(string(key));
}

std::filesystem::path Config::relative_to_file(const std::filesystem::path& p) const {
  return p.is_relative() ? std::filesystem::path(origin_).parent_path() / p : p;
}

std::string Config::string_or(std::string_view key, std::string fallback) const {
  return has(key) ? string(key) : fallback;
}

std::vector<std::string> Config::strings(std::string_view key) const {
  const toml::node* n = impl_->find(key);
  if (!n) throw ConfigError(source_of(key) + ": missing key '" + std::string(key) + "'");
  used_.insert(std::string(key));
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    if (!(*a)[i].is_string()) fail(key, "expected an array of strings");
    out.push_back((*a)[i].as_string()->get());
  }
  return out;
}

std::vector<std::string> Config::table_keys(std::string_view key) const {
  const toml::node* n = key.empty() ? &impl_->root : impl_->find(key);
  std::vector<std::string> out;
  if (!n) return out;
  const toml::table* t = n->as_table();
  if (!t) fail(key, "expected a table");
  for (auto&& [k, v] : *t) out.emplace_back(k.str());
  return out;
}

std::size_t Config::array_size(std::string_view key) const {
  const toml::node* n = impl_->find(key);
  if (!n) return 0;
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array (e.g. [[" + std::string(key) + "]] tables)");
  return a->size();
}

void Config::mark_used(std::string_view key) const {
  const toml::node* n = impl_->find(key);
  if (!n) return;
  std::vector<std::string> keys;
  collect_keys(*n, std::string(key), keys);
  used_.insert(keys.begin(), keys.end());
}

void Config::check_unused() const {
  std::vector<std::string> keys;
  collect_keys(impl_->root, "", keys);
  std::vector<std::string> unknown;
  for (const std::string& k : keys) {
    // A key counts as used if it or an ancestor (for arrays read whole) was read.
    bool ok = false;
    std::string prefix = k;
    while (true) {
      if (used_.count(prefix)) {
        ok = true;
        break;
      }
      const std::size_t dot = prefix.rfind('.');
      if (dot == std::string::npos) break;
      prefix.resize(dot);
    }
    if (!ok) unknown.push_back(k);
  }
  if (unknown.empty()) return;
  // A misspelt override is the user's command line, not the file: name it alone.
  for (const std::string& k : unknown)
    if (source_of(k) != origin_)
      throw ConfigError(source_of(k) + ": unknown key '" + k +
                        "' (misspelt, or not used by this command; see docs/config.md)");
  std::string s = origin_ + ": unknown key" + (unknown.size() > 1 ? "s" : "") + " ";
  for (std::size_t i = 0; i < unknown.size(); ++i) {
    const toml::node* n = impl_->find(unknown[i]);
    s += (i ? ", '" : "'") + unknown[i] + "'" + (n ? " = " + describe(*n) : "");
  }
  s += " (misspelt, or not used by this command; see docs/config.md)";
  throw ConfigError(s);
}

std::string Config::resolved_toml() const {
  std::ostringstream s;
  s << impl_->root;
  return s.str();
}

}  // namespace pipelines

#pragma once
/// \file TOML configuration with units, command-line overrides and unknown-key detection.
///
/// Keys are dotted paths; array elements are addressed by index: `spheres.3.radius`.
/// A physical value is a plain number in SI units, or a string with a unit, "4 mm" or
/// "15 GPa"; a unit of the wrong kind ("4 kg" for a length) is refused with the key and value.
/// Every key the program reads is recorded; check_unused() then refuses any other key, so a
/// typo (`frcition`) never passes silently (pbrt-v4 does the same).

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/units.hpp"

namespace pipelines {

/// Kind of physical quantity a key holds; decides the accepted units (the one unit table:
/// core/units.hpp).
using core::Unit;

/// Error in a configuration: names the file, the key and the value.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses "<number> <unit>" into SI for the given kind. \throws ConfigError naming `where`.
double parse_quantity(std::string_view text, Unit unit, std::string_view where);

class Config {
 public:
  /// Reads a TOML file and applies overrides of the form `dotted.key=value` (value in TOML
  /// syntax; a bare word is taken as a string). \throws ConfigError (unreadable, syntax).
  static Config load(const std::filesystem::path& file, const std::vector<std::string>& overrides);
  /// Parses TOML text (`origin` names it in messages).
  static Config parse(std::string_view text, std::string origin,
                      const std::vector<std::string>& overrides = {});

  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;
  ~Config();

  const std::string& origin() const { return origin_; }
  bool has(std::string_view key) const;

  /// Required number (SI after unit conversion). \throws ConfigError if missing or wrong type.
  double number(std::string_view key, Unit unit) const;
  double number_or(std::string_view key, Unit unit, double fallback) const;
  /// Three numbers (each may carry a unit).
  std::array<double, 3> vec3(std::string_view key, Unit unit) const;
  std::array<double, 3> vec3_or(std::string_view key, Unit unit,
                                std::array<double, 3> fallback) const;
  /// A list of numbers.
  std::vector<double> numbers(std::string_view key, Unit unit) const;
  long integer(std::string_view key) const;
  long integer_or(std::string_view key, long fallback) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, std::string fallback) const;
  /// A file path: string `key`, taken relative to the folder of the configuration file when
  /// it is relative. \throws ConfigError if missing or not a string.
  std::filesystem::path path(std::string_view key) const;
  /// `p` as path() resolves it (relative to the configuration file's folder).
  std::filesystem::path relative_to_file(const std::filesystem::path& p) const;
  std::vector<std::string> strings(std::string_view key) const;
  /// Names of the sub-keys of a table (empty if absent).
  std::vector<std::string> table_keys(std::string_view key) const;
  /// Length of an array (0 if absent).
  std::size_t array_size(std::string_view key) const;
  /// Marks a key and all below it as used (for sections read by someone else).
  void mark_used(std::string_view key) const;

  /// \throws ConfigError listing every key that was never read.
  void check_unused() const;
  /// The configuration with overrides applied, as TOML (for the run's output folder).
  std::string resolved_toml() const;

  /// Builds "FILE: key 'K' = V: MESSAGE" for errors raised by callers after reading a value;
  /// "--set 'K=V': key 'K' = V: MESSAGE" when the value came from a --set override (of K or
  /// of a table or array above it), which is where the user has to look.
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  /// "--set 'K=V'" of the override that gave `key` its value, or "FILE".
  std::string source_of(std::string_view key) const;
  /// For an error about a whole table or array element (a rule across its keys, a missing
  /// or wrong-typed table): source_of(table) when an override set it or a table above it,
  /// else the --set overrides of keys inside it ("--set 'A=1', --set 'B=2'"), else "FILE".
  std::string source_of_table(std::string_view table) const;

 private:
  Config();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string origin_;
  mutable std::set<std::string> used_;
  std::map<std::string, std::string, std::less<>> overrides_;  ///< key -> "key=value" as given
};

}  // namespace pipelines

#pragma once
/// \file Options and exit status shared by the subcommands of the `gangue` executable.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace pipelines {

/// Ends the program with `code` after printing what() (e.g. 130 after an interrupted run
/// wrote its checkpoint); main() turns it into the exit status.
class CommandExit : public std::runtime_error {
 public:
  CommandExit(const std::string& what, int code) : std::runtime_error(what), code(code) {}
  int code;
};

/// Options every subcommand that writes results accepts.
struct CommonOptions {
  std::filesystem::path out;      ///< --out DIR: results folder
  bool force = false;             ///< --force: replace files in an existing results folder
  std::uint64_t seed = 20240611;  ///< --seed N: random seed
  std::vector<std::string> set;   ///< --set key=value overrides of the config
  int threads = 0;                ///< --threads N (0 = OpenMP default)
};

/// Adds --out (default `default_out`), --force, --seed, --set and --threads to cmd.
/// `set_example`: a KEY=VALUE of this subcommand's own configuration shown in --set's help
/// (empty: none).
void add_common_options(CLI::App& cmd, CommonOptions& o, const std::string& default_out,
                        const std::string& set_example = "");
/// Applies --threads to OpenMP.
void apply_threads(int threads);

}  // namespace pipelines

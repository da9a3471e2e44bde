#pragma once
/// \file The examples `gangue --help` and each subcommand's --help show, in one table: the
/// help footers are built from it, and tests/pipelines/cli/help_examples_test.cpp runs every
/// line the help prints (from the repository root, on the shipped samples), so an example
/// cannot drift from what gangue accepts. Keep each one quick (seconds, not minutes).

#include <string>
#include <string_view>

namespace pipelines {

struct HelpExample {
  const char* command;  ///< the subcommand whose --help shows it
  const char* line;     ///< what a user types (from the repository root)
};

inline constexpr HelpExample kHelpExamples[] = {
    {"grade", "gangue grade --n 0.4 --dmax 40 --sieves 10,20,30,40"},
    {"shape", "gangue shape samples/photos --out out/shape"},
    {"clump", "gangue clump --class ellipsoid --dims 20,14,8 -n 12 --out out/clump"},
    {"dem",
     "gangue dem samples/dem/drum_pour.toml --set simulation.duration=\"0.05 s\" --out out/dem"},
    {"compress",
     "gangue compress samples/compress/ci.toml --set sample.mass=\"0.06 kg\" "
     "--set compression.target_stress=\"0.5 MPa\" --out out/ci"},
    {"calibrate", "gangue calibrate samples/calibrate/identify.toml --check"},
};

/// "Examples:" and the lines of `command` (all of them for an empty command); "" if none.
inline std::string help_examples(std::string_view command) {
  std::string s;
  for (const HelpExample& e : kHelpExamples)
    if (command.empty() || command == e.command) s += std::string("\n  ") + e.line;
  return s.empty() ? s : "\nExamples (from the repository root):" + s + "\n";
}

}  // namespace pipelines

#pragma once
// What the pipeline tests share: reading the shipped samples, the gangue material and floor
// every small scenario starts from, expecting a --set override to be refused naming itself,
// and running the gangue executable (GANGUE_BIN) on files in a temporary folder.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipelines/common/config.hpp"
#include "tests/pipelines/subprocess_util.hpp"

namespace test_util {

namespace fs = std::filesystem;

/// The text of `relative` under the source tree (samples/compress/n04.toml), "" if missing.
inline std::string source_text(const std::string& relative) {
  return test_subprocess::slurp(fs::path(GANGUE_SOURCE_DIR) / relative);
}

/// TOML: the study's gangue (samples/compress/ci.toml) as material "gangue".
inline const std::string kGangueMaterial = R"(
[materials.gangue]
density = "2700 kg/m^3"
youngs_modulus = "15 GPa"
poisson_ratio = 0.19
)";

/// TOML: kGangueMaterial, its gangue-gangue contact and a floor plane z = 0 of gangue: the
/// start of every small DEM scenario.
inline const std::string kGangueOnAFloor = kGangueMaterial + R"(
[[interactions]]
materials = ["gangue", "gangue"]
restitution = 0.5
static_friction = 0.4

[walls.floor]
type = "plane"
material = "gangue"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
)";

/// Expects `read(cfg)` to refuse `text` (named `origin`) read with the one `override`, with
/// a pipelines::ConfigError that starts with the override (the bad value is on the command
/// line, not in the file: docs/config.md) and names `key` and `value`.
template <class Read>
void expect_override_refused(Read read, const std::string& text, const std::string& origin,
                             const std::string& override, const std::string& key,
                             const std::string& value) {
  const pipelines::Config cfg = pipelines::Config::parse(text, origin, {override});
  try {
    read(cfg);
    ADD_FAILURE() << "accepted: --set " << override;
  } catch (const pipelines::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("--set '" + override + "'", 0), 0u) << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(value), std::string::npos) << m;
  }
}

/// A new empty folder in the system's temporary folder, named `prefix` + a unique suffix;
/// the caller removes it. \throws std::runtime_error when it cannot be made.
inline fs::path make_temp_dir(const std::string& prefix) {
  std::string templ = (fs::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (::mkdtemp(templ.data()) == nullptr)
    throw std::runtime_error("cannot make a temporary folder " + templ);
  return templ;
}

/// Writes `content` to dir/name (making the folders on the way) and returns that path.
inline fs::path write_file(const fs::path& dir, const std::string& name,
                           const std::string& content) {
  const fs::path p = dir / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

/// The exit status and the output (stdout and stderr) of one gangue run.
struct GangueRun {
  int code = -1;
  std::string output;
};

/// Runs `gangue ARGS` on one OpenMP thread with stdout and stderr into `log` (replaced), as a
/// user would (no shell between), and returns its exit status and output.
inline GangueRun run_gangue(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {"/usr/bin/env", "OMP_NUM_THREADS=1", GANGUE_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  std::error_code ec;
  fs::remove(log, ec);
  GangueRun r;
  r.code = test_subprocess::wait_for(test_subprocess::spawn(argv, log));
  r.output = test_subprocess::slurp(log);
  return r;
}

}  // namespace test_util

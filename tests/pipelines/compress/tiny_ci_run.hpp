#pragma once
// The tiny compression run of the checkpoint and saved-bed tests: samples/compress/ci.toml cut
// to ~46 particles in a 30 mm drum, loaded fast to 0.3 MPa (a few seconds, real contacts).
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pipelines::tiny_ci {

inline const std::filesystem::path kSample =
    std::filesystem::path(GANGUE_SOURCE_DIR) / "samples" / "compress" / "ci.toml";

inline const std::vector<std::string> kOverrides = {
    "sample.mass=\"0.1 kg\"",
    "drum.diameter=\"30 mm\"",
    "grading.d_max=\"10 mm\"",
    "grading.sieves=[\"5 mm\",\"7.5 mm\",\"10 mm\"]",
    "grading.cutoff=\"5 mm\"",
    "compression.target_stress=\"0.3 MPa\"",
    "analysis.stresses=[\"0.1 MPa\"]",
    "output.vtk=false",
    "output.plots=false",
    "deposition.settle_speed=\"0.02 m/s\"",
    "compression.rate=\"0.3 m/s\""};

/// An empty folder `<tmp>/<prefix>_<name>_<pid>`.
inline std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  (prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace pipelines::tiny_ci

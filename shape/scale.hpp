#pragma once
/// \file The scale of a photograph [mm/px] from a sidecar file next to it.
#include <filesystem>
#include <optional>

namespace shape {

/// The scale of `photo` from a sidecar "<photo>.scale" (e.g. "gravel.jpg.scale") or
/// "<stem>.scale" ("gravel.scale") in the same folder, the first that exists. Its text is
/// "mm_per_px = X" or just X, with X > 0 [mm/px]; whitespace and a trailing newline are fine.
/// Returns std::nullopt when neither file exists (the photo is unscaled).
/// \throws std::invalid_argument naming the sidecar and quoting its text when it holds anything
/// else (another key, a non-positive or non-finite number, trailing text).
std::optional<double> read_scale_sidecar(const std::filesystem::path& photo);

}  // namespace shape

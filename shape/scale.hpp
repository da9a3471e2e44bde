#pragma once
/// \file The scale of a photograph [mm/px] from a sidecar file next to it.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shape/contour.hpp"

namespace shape {

/// The scale of `photo` from a sidecar "<photo>.scale" (e.g. "gravel.jpg.scale") or
/// "<stem>.scale" ("gravel.scale") in the same folder, the first that exists. Its text is
/// "mm_per_px = X" or just X, with X > 0 [mm/px]; whitespace and a trailing newline are fine.
/// Returns std::nullopt when neither file exists (the photo is unscaled).
/// \throws std::invalid_argument naming the sidecar and quoting its text when it holds anything
/// else (another key, a non-positive or non-finite number, trailing text).
std::optional<double> read_scale_sidecar(const std::filesystem::path& photo);

/// A reference object of known size laid in the photo beside the particles (a coin, a
/// printed disc or square): the photo's scale follows from its measured size.
struct ScaleMarker {
  enum class Kind { kDisc, kSquare };
  Kind kind = Kind::kDisc;
  double size_mm = 0;  ///< disc diameter or square side [mm]
};

/// Parses "disc:24.25" or "square:20" (size in mm, > 0).
/// \throws std::invalid_argument quoting the text and the expected form.
ScaleMarker parse_scale_marker(std::string_view text);

/// The particle taken for the marker and the scale it gives.
struct MarkerMatch {
  int index = -1;        ///< into the outlines given
  double mm_per_px = 0;  ///< [mm/px]
  double score = 0;      ///< shape likeness in [0, 1] (1 = perfect disc / square)
  double runner_up = 0;  ///< score of the next best outline
};

/// Shape likeness of an outline to the marker's kind, in [0, 1]:
/// disc: circularity 4 pi A / P^2 (capped at 1) x Feret min / Feret max;
/// square: A / (L I) of the minimum-area rectangle x its I / L.
/// Natural grains rarely exceed 0.9; a digitised disc or square of >= 20 px scores > 0.95.
double marker_likeness(const Outline& outline_px, ScaleMarker::Kind kind);

/// The outline most like the marker, and the scale from its size: disc d = sqrt(4 A / pi),
/// square side = sqrt(A). \throws std::invalid_argument when no outline scores at least
/// `min_score`, naming the best one's score, or when two score within 0.01 of each other
/// (ambiguous: two markers, or a grain as regular as the marker).
MarkerMatch find_scale_marker(const std::vector<Outline>& outlines_px, const ScaleMarker& marker,
                              double min_score = 0.93);

}  // namespace shape

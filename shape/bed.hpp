#pragma once
/// \file Which kind of photo this is: separate particles on a background, or a packed bed of
/// touching grains with no background (--bed auto).
///
/// The test, on what segment() makes of the photo. A background is one smooth colour: the
/// pixels segment() leaves as background sit well below its colour-distance threshold (their
/// median distance over the threshold, the *spread*, is 0.01 on black scans, 0.10 on the red
/// board, at most 0.24 on the noisy, shadowed synthetic scenes), and its open part (farther
/// than kOpenBackgroundReach x the short side from the foreground) is smoother than the
/// photo as a whole (mean grey gradient over the open background / over the photo, the
/// *texture*: 0.001 on scans, 0.29 on the red board, at most 0.60 on synthetic scenes). On a
/// packed bed the "background" is other grains and sand, spread over the whole range below
/// the threshold (0.27-0.57) and as rough as the rest (0.65-1.04). A photo is a packed bed
/// when spread x texture >= kPackedBedScore: measured 0.03 (red board) and <= 0.13
/// (synthetic) for separate particles, >= 0.20 on the seven packed photos of
/// ../shared/data/photos (bench/shape_eval prints the table).

#include <string>
#include <string_view>

#include "shape/segment.hpp"

namespace shape {

/// The two kinds of photo, and the automatic choice between them.
enum class BedKind { kAuto, kSeparate, kPacked };
/// "auto", "separate", "packed".
std::string to_string(BedKind k);
/// Inverse of to_string; also takes "plain" for kSeparate (the former name).
/// \throws std::invalid_argument quoting the text and the choices.
BedKind bed_kind_from_string(std::string_view text);

/// Score spread x texture from which a photo is taken for a packed bed [-].
inline constexpr double kPackedBedScore = 0.16;

/// The choice and why.
struct BedDecision {
  BedKind kind = BedKind::kSeparate;    ///< kSeparate or kPacked, never kAuto
  bool automatic = false;               ///< chosen by detect_bed(), not given
  double score = 0;                     ///< spread x texture, the statistic tested [-]
  double open_background_fraction = 0;  ///< Segmentation::open_background_fraction [-]
  double foreground_fraction = 0;       ///< share of the support above the threshold [-]
  double background_spread = 0;         ///< Segmentation::background_spread [-]
  double background_texture = 1;        ///< Segmentation::background_texture [-]
  std::string reason;                   ///< one line, with the numbers
};

/// Applies the test above to segment()'s result for the photo.
BedDecision detect_bed(const Segmentation& separate);

}  // namespace shape

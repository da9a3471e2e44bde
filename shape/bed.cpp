#include "shape/bed.hpp"

#include <cstdio>
#include <stdexcept>

namespace shape {

std::string to_string(BedKind k) {
  switch (k) {
    case BedKind::kAuto:
      return "auto";
    case BedKind::kSeparate:
      return "separate";
    case BedKind::kPacked:
      return "packed";
  }
  return "auto";
}

BedKind bed_kind_from_string(std::string_view text) {
  if (text == "auto") return BedKind::kAuto;
  if (text == "separate" || text == "plain") return BedKind::kSeparate;
  if (text == "packed") return BedKind::kPacked;
  throw std::invalid_argument("bed '" + std::string(text) +
                              "': expected auto, separate (or plain) or packed");
}

BedDecision detect_bed(const Segmentation& s) {
  BedDecision d;
  d.automatic = true;
  d.open_background_fraction = s.open_background_fraction;
  d.foreground_fraction = s.foreground_fraction;
  d.background_spread = s.background_spread;
  d.background_texture = s.background_texture;
  d.score = s.background_spread * s.background_texture;
  d.kind = d.score >= kPackedBedScore ? BedKind::kPacked : BedKind::kSeparate;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: background spread %.2f x texture %.2f = %.2f (packed from %.2f; a plain "
                "background is one smooth colour)",
                d.kind == BedKind::kPacked ? "packed bed" : "separate particles",
                s.background_spread, s.background_texture, d.score, kPackedBedScore);
  d.reason = buf;
  return d;
}

}  // namespace shape

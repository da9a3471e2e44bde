#pragma once
/// \file The per-photo pipeline of `gangue shape`: read the photo, find its scale, choose and
/// run the segmenter (separate particles or packed bed), measure and classify every particle,
/// draw the overlay and the label image. Returns plain data; writing files and reporting is
/// the caller's (pipelines/).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shape/bed.hpp"
#include "shape/classify.hpp"
#include "shape/image.hpp"
#include "shape/measure.hpp"
#include "shape/ruler.hpp"
#include "shape/scale.hpp"
#include "shape/segment.hpp"

namespace shape {

/// Everything that steers process_photo(); validate() checks it.
struct PhotoSettings {
  SegmentSettings segment;            ///< separate particles on a background (segment())
  PackedBedSettings packed;           ///< packed beds (segment_packed())
  BedKind bed = BedKind::kAuto;       ///< kAuto: detect_bed() chooses per photo
  double mm_per_px = 0;               ///< scale for every photo [mm/px]; 0 = not given
  std::optional<ScaleMarker> marker;  ///< a known-size object in every photo
  /// A ruler in every photo (find_ruler()); its graduation_mm is the spacing of the finest
  /// graduation [mm]. Not with mm_per_px or marker.
  std::optional<RulerSettings> ruler;
};

/// \throws std::invalid_argument naming the setting and its value.
void validate(const PhotoSettings& s);

/// Sets one setting by its key: `segment.FIELD` (SegmentSettings: segment()),
/// `segment.packed.FIELD` (PackedBedSettings: segment_packed()), or `bed`. Numbers as text,
/// booleans true/false/1/0, enums by name (segment.threshold otsu|adaptive,
/// segment.colour_space auto|lab|rgb|background_hue; bed auto|separate|packed).
/// \throws std::invalid_argument for an unknown key (listing the known ones) or a value that
/// is not of the key's kind; the range is checked by validate().
void set_photo_setting(PhotoSettings& s, std::string_view key, std::string_view value);

/// Every key set_photo_setting() knows, sorted.
std::vector<std::string> photo_setting_keys();

/// \throws std::invalid_argument naming the key when one of `keys` (given with
/// set_photo_setting) would not be used with s.bed: `segment.packed.*` with a separate bed,
/// `segment.*` with a packed bed unless side views are processed (they use segment()).
void check_settings_used(const PhotoSettings& s, const std::vector<std::string>& keys,
                         bool has_side_views);

/// One photo to process and what goes with it.
struct PhotoInput {
  std::filesystem::path photo;
  std::optional<std::filesystem::path> side_view;  ///< NAME_side.EXT, particles in a row
  std::map<int, double> thickness_mm;              ///< particle id -> S [mm] (--thickness)
};

/// One measured particle.
struct PhotoParticle {
  int id = 0;  ///< as in the label image and particles.csv
  ParticleMeasurement m;
  Classification cls;
  std::string thickness_source;    ///< "", "side view", "thickness csv"
  double side_rectangularity = 0;  ///< NaN without a side view
  bool was_split = false;
  Eigen::Vector2d centroid_px{0, 0};
  Outline outline_px;
  Outline side_outline_px;  ///< its side-view silhouette (image frame, y down) [px]; empty if none
};

/// Where the photo's scale came from.
enum class ScaleSource { kNone, kGiven, kMarker, kSidecar, kRuler };
/// "none", "given", "marker", "sidecar", "ruler".
std::string to_string(ScaleSource s);

/// What process_photo() found.
struct PhotoResult {
  std::vector<PhotoParticle> particles;
  double mm_per_px = 0;  ///< [mm/px]; 0 = unscaled
  ScaleSource scale_source = ScaleSource::kNone;
  std::optional<MarkerMatch> marker;  ///< index = the marker's particle id
  std::optional<RulerMatch> ruler;    ///< the ruler's graduation, when it set the scale
  int n_removed_ruler = 0;            ///< particles dropped as part of the ruler
  BedDecision bed;                    ///< which segmenter ran and why
  int n_removed_border = 0;
  int n_removed_small = 0;
  int n_split = 0;
  bool board_found = false;
  double threshold = 0;  ///< segment()'s colour-distance threshold
  bool side_view_used = false;
  std::vector<std::string> problems;  ///< each naming the photo; the photo still counts
  Image overlay;                      ///< the photo with outlines, ids and classes
  LabelImage labels;                  ///< 0 background, particle id elsewhere (marker: 0)
};

/// Processes one photo. With a ruler, every particle with a pixel inside the ruler's strip is
/// dropped, as at the photo's border (the ruler and its pieces are not particles, a grain
/// partly under it has a cut outline; their labels are 0), and the strip is drawn white,
/// "ruler", in the overlay.
/// Problems that leave the photo usable (no scale, marker or ruler not found,
/// side view not usable, thickness without scale, no particles) go into `problems`.
/// \throws std::invalid_argument / std::runtime_error (naming the file) when the photo cannot
/// be read, its sidecar is malformed, or the settings are bad.
PhotoResult process_photo(const PhotoInput& in, const PhotoSettings& settings);

}  // namespace shape

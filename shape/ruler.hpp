#pragma once
/// \file The scale of a photograph [mm/px] from a ruler or folding rule lying in it: the
/// periodic graduation along one of its straight edges, with the scale's uncertainty and the
/// strip the ruler covers (so the pipeline can leave it out of the particles and draw it).

#include <Eigen/Core>
#include <optional>

#include "shape/contour.hpp"
#include "shape/image.hpp"

namespace shape {

/// What marks the scale: a ruler's ticks, or a scale card's bar of equal light and dark
/// blocks (the GSA photo scale card's centimetre bar: graduation_mm = 10).
enum class RulerPattern { kTicks, kBlocks };

/// What find_ruler() looks for.
struct RulerSettings {
  RulerPattern pattern = RulerPattern::kTicks;
  /// spacing of the ruler's finest graduation [mm] (1: mm ticks); for kBlocks the length of
  /// one block (a light and a dark block make one period of the bar)
  double graduation_mm = 1;
  int min_periods = 12;        ///< the graduation must repeat over at least this many ticks
  double min_period_px = 3;    ///< finest tick spacing searched [px]
  double max_period_px = 150;  ///< coarsest tick spacing searched [px]
  /// Power of the graduation's spectral peak over the median power of the strip's spectrum
  /// (noise and grain texture stay far below: white noise peaks at ~10-15 over ~1000 bins).
  double min_peak_ratio = 60;
  /// Largest RMS scatter of the graduation's phase along the strip about a constant period
  /// [rad] (0.4 rad = 6 % of a tick spacing): beyond it the strip is not one regular pattern.
  double max_phase_rms = 0.4;
  double min_edge_length_px = 60;  ///< shortest straight edge tried as the ruler's [px]
  /// kBlocks: the card around its bar, left out of the particles with it [mm] (0 = the bar's
  /// strip only): past the centre of the first and of the last light block along the bar, and
  /// across it on the near and the far side. The far side is the darker of the two lines
  /// card_side_probe_mm from the bar's axis, along it. The GSA card: 52, 10, 72 and 10 mm
  /// (gsa_card_settings(); 10 mm from the CM bar lies the card's plain dark bar).
  double card_along_mm = 0, card_near_mm = 0, card_far_mm = 0;
  double card_side_probe_mm = 10;
};

/// The GSA photo scale card: its CM bar's 1 cm blocks, and the card's extent around the bar
/// (measured on the card in ../shared's Barton Creek photo: 41 and 51 mm past the first and last
/// light block, 9 mm on the bar's outer side, 71 mm on the inner, each rounded up).
RulerSettings gsa_card_settings();

/// Checks the settings. \throws std::invalid_argument naming the field and its value.
void validate(const RulerSettings& s);

/// A rectangle of the photo to search in [px]; width or height 0 = the whole photo.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

/// The graduation found and the scale it gives.
struct RulerMatch {
  double mm_per_px = 0;              ///< graduation_mm / period_px [mm/px]
  double mm_per_px_uncertainty = 0;  ///< expanded (2 sigma, ~95 %) uncertainty [mm/px]
  double period_px = 0;              ///< tick spacing along the ruler [px]
  double period_uncertainty_px = 0;  ///< 2 sigma [px]
  int n_periods = 0;                 ///< ticks the regular stretch spans
  double peak_ratio = 0;             ///< spectral peak over median power (see RulerSettings)
  double phase_rms = 0;              ///< phase scatter about the fitted period [rad]
  Eigen::Vector2d start_px{0, 0};    ///< graduated stretch of the ruler's edge: first end [px]
  Eigen::Vector2d end_px{0, 0};      ///< ... and the other end [px]
  /// The strip the ruler covers along the graduated stretch (the tick band and the plain
  /// ruler surface beside it), 4 corners, image coordinates [px].
  Outline strip_px;
  /// Strips of further stretches with the same graduation (period within 2 %) that lie past
  /// an end of the graduated stretch along its axis, outside strip_px and each other: the
  /// next leg of a folding rule past its joint, or a second ruler beyond the first. They do
  /// not enter the scale; particles in them are dropped too.
  std::vector<Outline> more_strips_px;
  int n_edges_tried = 0;  ///< straight edges examined
};

/// Finds a ruler's graduation in `photo` (grey or BGR), inside `region` if given (a
/// settings.pattern of kBlocks goes to find_block_bar() instead):
/// 1. candidate edges: long straight segments (Canny edges, probabilistic Hough) of at least
///    min_edge_length_px, near-duplicates merged;
/// 2. on each side of each edge, the grey levels are sampled in a strip parallel to it
///    (bilinear, 1 px steps) and averaged across in 2 px bands; each band's profile along the
///    edge is detrended, Hann-windowed and Fourier transformed (zero-padded x4); its strongest
///    peak between 1/max_period_px and 1/min_period_px, moved down to the fundamental when the
///    power at half or a third of its frequency is >= 1/4 of it (a comb of thin ticks has all
///    harmonics), gives the band's period and peak ratio;
/// 3. the finest period shared (within 3 %) by >= 2 adjacent bands above min_peak_ratio is
///    the graduation (deeper bands that hold only the long ticks show a multiple of it); their
///    profiles are averaged;
/// 4. the period is refined by the phase of that profile, demodulated at the FFT frequency in
///    consecutive windows of >= 3 periods: the windows where the ticks' amplitude falls below
///    1/4 of the median (past the ruler's end) are trimmed off, and a straight line fitted to
///    the phase along the remaining stretch gives the frequency correction and, from its
///    residuals, the standard error of the period (a fit over all the periods); the stretch
///    must span >= min_periods ticks with phase RMS <= max_phase_rms;
/// 5. the strip is the tick band widened across the rows beside it whose grey levels stay
///    with the ruler surface's (>= 50 % of the row within 30 % of the tick contrast of the
///    surface level), crossing gaps (printed numbers) as wide as the tick band.
/// Among all edges and sides the one with the highest peak ratio wins; other stretches of the
/// same graduation elsewhere in the photo are returned as more_strips_px.
/// The uncertainty is 2 x the standard error of the fitted period, and never less than 1/(20 n)
/// of it for n ticks (a twentieth of a period over the whole stretch: below what rendered
/// rulers show for interpolation and tick shape). It is statistical only: lens distortion,
/// perspective and a ruler above or below the grains' plane add to it.
/// \throws std::invalid_argument when no strip holds a graduation that passes, naming how many
/// edges were tried and the best peak ratio and period seen (never a made-up scale).
RulerMatch find_ruler(const Image& photo, const RulerSettings& s,
                      std::optional<PixelRect> region = std::nullopt);

/// Finds a scale card's bar of equal light and dark blocks (RulerPattern::kBlocks): at each
/// of a ladder of grey thresholds (80, 90, ..., 240) the light components whose pixels fill
/// >= 85 % of their minimum-area rectangle (aspect <= 3) are the candidate blocks; from every
/// two of similar area (within 30 %) whose centres are 1.5-3.5 block sides apart, a run is grown
/// both ways by the same step (each next centre within 12 % of a step of where the step puts
/// it), and kept when the middle third between each two neighbours is darker than the
/// threshold. The longest run over all thresholds wins (ties: the smaller residual); its
/// centres' positions along the run, fitted against their index by a straight line, give the
/// period (two blocks) and, from the residuals, its standard error. The run must span
/// >= min_periods periods with a phase RMS (2 pi residual RMS / period) <= max_phase_rms.
/// mm_per_px = graduation_mm / (period / 2); the uncertainty is 2 standard errors, at least
/// 1/(20 n) of the period for n periods. The strip is the bar from half a period before the
/// first light block to half a period past the last, 3 block widths across; peak_ratio is 0.
/// \throws std::invalid_argument when no run passes, naming the longest run seen.
RulerMatch find_block_bar(const Image& photo, const RulerSettings& s,
                          std::optional<PixelRect> region = std::nullopt);

/// Whether point p lies inside the convex polygon (any orientation).
bool inside_convex_polygon(const Outline& poly, const Eigen::Vector2d& p);

}  // namespace shape

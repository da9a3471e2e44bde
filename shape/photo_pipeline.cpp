#include "shape/photo_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "shape/overlay.hpp"

namespace shape {

void validate(const PhotoSettings& s) {
  validate(s.segment);
  validate(s.packed);
  if (!(s.mm_per_px >= 0) || !std::isfinite(s.mm_per_px))
    throw std::invalid_argument("mm_per_px = " + std::to_string(s.mm_per_px) +
                                ": must be > 0 (or 0 for none)");
  if (s.marker && s.mm_per_px > 0)
    throw std::invalid_argument("a scale marker and mm_per_px = " + std::to_string(s.mm_per_px) +
                                ": give one of them (the marker sets each photo's scale)");
  if (s.ruler && s.mm_per_px > 0)
    throw std::invalid_argument("a ruler and mm_per_px = " + std::to_string(s.mm_per_px) +
                                ": give one of them (the ruler sets each photo's scale)");
  if (s.ruler && s.marker)
    throw std::invalid_argument(
        "a ruler and a scale marker: give one of them (each sets the photo's scale)");
  if (s.ruler) validate(*s.ruler);
  if (s.marker && !(s.marker->size_mm > 0))
    throw std::invalid_argument("scale marker size " + std::to_string(s.marker->size_mm) +
                                " mm: must be > 0");
}

std::string to_string(ScaleSource s) {
  switch (s) {
    case ScaleSource::kNone:
      return "none";
    case ScaleSource::kGiven:
      return "given";
    case ScaleSource::kMarker:
      return "marker";
    case ScaleSource::kSidecar:
      return "sidecar";
    case ScaleSource::kRuler:
      return "ruler";
  }
  return "none";
}

namespace {

std::string fmt_mm(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

double parse_number(std::string_view key, std::string_view text) {
  const std::string t(text);
  try {
    std::size_t used = 0;
    const double v = std::stod(t, &used);
    if (used == t.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(std::string(key) + " = '" + t + "': not a number");
}

int parse_int(std::string_view key, std::string_view text) {
  const double v = parse_number(key, text);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw std::invalid_argument(std::string(key) + " = '" + std::string(text) +
                                "': expected a whole number");
  return static_cast<int>(v);
}

bool parse_bool(std::string_view key, std::string_view text) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw std::invalid_argument(std::string(key) + " = '" + std::string(text) +
                              "': expected true or false");
}

using Setter = std::function<void(PhotoSettings&, std::string_view key, std::string_view)>;

template <class T>
Setter number(T PhotoSettings::*part, double T::*field) {
  return [=](PhotoSettings& s, std::string_view k, std::string_view v) {
    (s.*part).*field = parse_number(k, v);
  };
}
template <class T>
Setter integer(T PhotoSettings::*part, int T::*field) {
  return [=](PhotoSettings& s, std::string_view k, std::string_view v) {
    (s.*part).*field = parse_int(k, v);
  };
}
template <class T>
Setter boolean(T PhotoSettings::*part, bool T::*field) {
  return [=](PhotoSettings& s, std::string_view k, std::string_view v) {
    (s.*part).*field = parse_bool(k, v);
  };
}

const std::map<std::string, Setter, std::less<>>& setters() {
  using P = PackedBedSettings;
  using S = SegmentSettings;
  constexpr auto seg = &PhotoSettings::segment;
  constexpr auto pk = &PhotoSettings::packed;
  static const std::map<std::string, Setter, std::less<>> table = {
      {"bed", [](PhotoSettings& s, std::string_view,
                 std::string_view v) { s.bed = bed_kind_from_string(v); }},
      {"segment.threshold",
       [](PhotoSettings& s, std::string_view k, std::string_view v) {
         if (v == "otsu")
           s.segment.threshold = ThresholdMethod::kOtsu;
         else if (v == "adaptive")
           s.segment.threshold = ThresholdMethod::kAdaptive;
         else
           throw std::invalid_argument(std::string(k) + " = '" + std::string(v) +
                                       "': expected otsu or adaptive");
       }},
      {"segment.colour_space",
       [](PhotoSettings& s, std::string_view k, std::string_view v) {
         if (v == "auto")
           s.segment.colour_space = ColourSpace::kAuto;
         else if (v == "lab")
           s.segment.colour_space = ColourSpace::kLab;
         else if (v == "rgb")
           s.segment.colour_space = ColourSpace::kRgb;
         else if (v == "background_hue")
           s.segment.colour_space = ColourSpace::kBackgroundHue;
         else
           throw std::invalid_argument(std::string(k) + " = '" + std::string(v) +
                                       "': expected auto, lab, rgb or background_hue");
       }},
      {"segment.adaptive_block_px", integer(seg, &S::adaptive_block_px)},
      {"segment.adaptive_offset", number(seg, &S::adaptive_offset)},
      {"segment.lightness_weight", number(seg, &S::lightness_weight)},
      {"segment.flatten_lighting", boolean(seg, &S::flatten_lighting)},
      {"segment.background_margin_px", integer(seg, &S::background_margin_px)},
      {"segment.opening_radius_px", integer(seg, &S::opening_radius_px)},
      {"segment.min_area_px", number(seg, &S::min_area_px)},
      {"segment.remove_border", boolean(seg, &S::remove_border)},
      {"segment.support_rim_px", integer(seg, &S::support_rim_px)},
      {"segment.split_touching", boolean(seg, &S::split_touching)},
      {"segment.split_neck_ratio", number(seg, &S::split_neck_ratio)},
      {"segment.smoothing_sigma_px", number(seg, &S::smoothing_sigma_px)},
      {"segment.packed.model_file",
       [](PhotoSettings& s, std::string_view k, std::string_view v) {
         std::ifstream in{std::string(v), std::ios::binary};
         if (!in)
           throw std::invalid_argument(std::string(k) + " = '" + std::string(v) +
                                       "': cannot open the model file");
         s.packed.model.assign(std::istreambuf_iterator<char>(in), {});
       }},
      {"segment.packed.marker_probability", number(pk, &P::marker_probability)},
      {"segment.packed.marker_erosion_px", number(pk, &P::marker_erosion_px)},
      {"segment.packed.split_h_px", number(pk, &P::split_h_px)},
      {"segment.packed.grain_margin", number(pk, &P::grain_margin)},
      {"segment.packed.edge_weight", number(pk, &P::edge_weight)},
      {"segment.packed.grow_px", integer(pk, &P::grow_px)},
      {"segment.packed.merge_edge_below", number(pk, &P::merge_edge_below)},
      {"segment.packed.merge_min_solidity", number(pk, &P::merge_min_solidity)},
      {"segment.packed.merge_min_contact", number(pk, &P::merge_min_contact)},
      {"segment.packed.min_mean_interior", number(pk, &P::min_mean_interior)},
      {"segment.packed.min_rim_edge", number(pk, &P::min_rim_edge)},
      {"segment.packed.min_area_px", number(pk, &P::min_area_px)},
      {"segment.packed.remove_border", boolean(pk, &P::remove_border)},
      {"segment.packed.smoothing_sigma_px", number(pk, &P::smoothing_sigma_px)},
  };
  return table;
}

// Segments with the chosen (or detected) segmenter.
Segmentation segment_bed(const Image& img, const PhotoSettings& st, BedDecision& bed) {
  if (st.bed == BedKind::kPacked) {
    bed.kind = BedKind::kPacked;
    bed.reason = "packed bed: as asked";
    return segment_packed(img, st.packed);
  }
  Segmentation s = segment(img, st.segment);
  if (st.bed == BedKind::kSeparate) {
    bed.kind = BedKind::kSeparate;
    bed.open_background_fraction = s.open_background_fraction;
    bed.foreground_fraction = s.foreground_fraction;
    bed.reason = "separate particles: as asked";
    return s;
  }
  bed = detect_bed(s);
  return bed.kind == BedKind::kPacked ? segment_packed(img, st.packed) : s;
}

}  // namespace

void set_photo_setting(PhotoSettings& s, std::string_view key, std::string_view value) {
  const auto it = setters().find(key);
  if (it == setters().end()) {
    std::string known;
    for (const std::string& k : photo_setting_keys()) known += " " + k;
    throw std::invalid_argument("unknown setting '" + std::string(key) + "'; known:" + known);
  }
  it->second(s, key, value);
}

std::vector<std::string> photo_setting_keys() {
  std::vector<std::string> keys;
  for (const auto& [k, f] : setters()) keys.push_back(k);
  return keys;
}

void check_settings_used(const PhotoSettings& s, const std::vector<std::string>& keys,
                         bool has_side_views) {
  for (const std::string& k : keys) {
    const bool packed_key = k.rfind("segment.packed.", 0) == 0;
    const bool separate_key = !packed_key && k.rfind("segment.", 0) == 0;
    if (packed_key && s.bed == BedKind::kSeparate)
      throw std::invalid_argument("setting " + k +
                                  " is not used: the bed is 'separate', so the packed-bed "
                                  "segmenter never runs (use bed auto or packed)");
    if (separate_key && s.bed == BedKind::kPacked && !has_side_views)
      throw std::invalid_argument("setting " + k +
                                  " is not used: the bed is 'packed' and there is no side view, "
                                  "so segment() never runs (packed-bed settings are "
                                  "segment.packed.*)");
  }
}

PhotoResult process_photo(const PhotoInput& in, const PhotoSettings& st) {
  validate(st);
  const std::string name = in.photo.string();
  PhotoResult r;
  auto problem = [&](const std::string& msg) { r.problems.push_back(name + ": " + msg); };
  const Image img = read_image(in.photo);
  Segmentation s = segment_bed(img, st, r.bed);

  // Scale: given, else the marker, else the sidecar.
  std::vector<OverlayItem> items;
  if (st.mm_per_px > 0) {
    r.mm_per_px = st.mm_per_px;
    r.scale_source = ScaleSource::kGiven;
  } else if (st.marker) {
    // The marker is not a particle: it sets the scale and leaves the particle list.
    std::vector<Outline> outlines;
    for (const auto& p : s.particles) outlines.push_back(p.outline_px);
    try {
      MarkerMatch m = find_scale_marker(outlines, *st.marker);
      const DetectedParticle& mp = s.particles[static_cast<std::size_t>(m.index)];
      r.mm_per_px = m.mm_per_px;
      r.scale_source = ScaleSource::kMarker;
      items.push_back({mp.outline_px, mp.id, "scale marker", 5});
      const auto at = s.particles.begin() + m.index;
      m.index = mp.id;
      r.marker = m;
      s.particles.erase(at);
    } catch (const std::invalid_argument& e) {
      problem(std::string("marker ") +
              (st.marker->kind == ScaleMarker::Kind::kDisc ? "disc:" : "square:") +
              fmt_mm(st.marker->size_mm) + ": " + e.what() +
              "; the photo's scale falls back to its .scale file, if any");
    }
  }
  if (st.ruler) {
    try {
      RulerMatch m = find_ruler(img, *st.ruler);
      r.mm_per_px = m.mm_per_px;
      r.scale_source = ScaleSource::kRuler;
      // The ruler is not a particle, and a grain it covers in part has a cut outline: like
      // the photo's border, every particle with pixels in its strip is dropped.
      auto in_ruler = [&](const Eigen::Vector2d& q) {
        if (inside_convex_polygon(m.strip_px, q)) return true;
        for (const Outline& o : m.more_strips_px)
          if (inside_convex_polygon(o, q)) return true;
        return false;
      };
      std::set<std::int32_t> touching;
      for (int y = 0; y < s.labels.height; ++y)
        for (int x = 0; x < s.labels.width; ++x) {
          const std::int32_t l = s.labels.labels[static_cast<std::size_t>(y) * s.labels.width + x];
          if (l && !touching.count(l) && in_ruler(Eigen::Vector2d(x, y))) touching.insert(l);
        }
      const auto n_before = s.particles.size();
      std::erase_if(s.particles, [&](const DetectedParticle& p) {
        return touching.count(p.id) > 0 || in_ruler(p.centroid_px);
      });
      r.n_removed_ruler = static_cast<int>(n_before - s.particles.size());
      std::ostringstream lab;
      const bool card = st.ruler->pattern == RulerPattern::kBlocks;
      lab << std::setprecision(4) << (card ? "scale card " : "ruler ") << m.mm_per_px << " +- "
          << std::setprecision(2) << m.mm_per_px_uncertainty << " mm/px";
      items.push_back({m.strip_px, 0, lab.str(), 5});
      for (const Outline& o : m.more_strips_px)
        items.push_back({o, 0, "ruler (same graduation)", 5});
      r.ruler = std::move(m);
    } catch (const std::invalid_argument& e) {
      problem(std::string(st.ruler->pattern == RulerPattern::kBlocks ? "scale card (blocks of "
                                                                     : "ruler (graduation ") +
              fmt_mm(st.ruler->graduation_mm) + " mm): " + e.what() +
              "; the photo's scale falls back to its .scale file, if any");
    }
  }
  if (!(r.mm_per_px > 0)) {
    if (const auto side = read_scale_sidecar(in.photo)) {
      r.mm_per_px = *side;
      r.scale_source = ScaleSource::kSidecar;
    }
  }
  if (!(r.mm_per_px > 0))
    problem("no scale (give --mm-per-px or a " + in.photo.stem().string() +
            ".scale file with 'mm_per_px = X'); sizes in px only, size class 'unscaled'");
  if (s.particles.empty()) problem("no particles found");

  // Side view, if any: particles in a row, paired by left-to-right order.
  std::vector<SideView> side;
  std::vector<Outline> ss_outlines;  // the side silhouettes, image frame (y down) [px]
  std::vector<int> pairing;
  if (in.side_view) {
    try {
      const Segmentation ss = segment(read_image(*in.side_view), side_view_settings(st.segment));
      std::vector<double> px, sx;
      for (const auto& p : s.particles) px.push_back(p.centroid_px.x());
      for (const auto& p : ss.particles) {
        side.push_back(measure_side_view(p.outline_px));
        ss_outlines.push_back(p.outline_px);
        sx.push_back(side.back().centroid_x_px);
      }
      pairing = pair_by_x_order(px, sx);
      r.side_view_used = true;
    } catch (const std::exception& e) {
      r.problems.push_back(in.side_view->string() + ": side view not used: " + e.what());
      side.clear();
      ss_outlines.clear();
      pairing.clear();
    }
  }

  std::set<int> kept;
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const DetectedParticle& p = s.particles[k];
    PhotoParticle q;
    q.id = p.id;
    q.was_split = p.was_split;
    q.centroid_px = p.centroid_px;
    q.outline_px = p.outline_px;
    q.side_rectangularity = std::nan("");
    double t_px = 0;
    if (!pairing.empty()) {
      t_px = side[static_cast<std::size_t>(pairing[k])].height_px;
      q.side_rectangularity = side[static_cast<std::size_t>(pairing[k])].rectangularity;
      q.side_outline_px = ss_outlines[static_cast<std::size_t>(pairing[k])];
      q.thickness_source = "side view";
    } else if (auto t = in.thickness_mm.find(p.id); t != in.thickness_mm.end()) {
      if (r.mm_per_px > 0) {
        t_px = t->second / r.mm_per_px;
        q.thickness_source = "thickness csv";
      } else {
        problem("thickness of particle " + std::to_string(p.id) +
                " ignored: the photo has no scale");
      }
    }
    q.m = measure_particle(p, t_px);
    ClassifierInput ci;
    ci.elongation = q.m.indices_px.elongation;
    ci.rectangularity = q.m.indices_px.rectangularity;
    ci.flatness = q.m.indices_px.flatness;
    ci.side_rectangularity = q.side_rectangularity;
    ci.triangularity = q.m.complex.minus(2);
    ci.squareness = q.m.complex.minus(3);
    q.cls = classify(ci);
    items.push_back({p.outline_px, p.id,
                     to_string(q.cls.shape) + (q.cls.cannot_tell_apart.empty() ? "" : "?"),
                     static_cast<int>(q.cls.shape)});
    kept.insert(p.id);
    r.particles.push_back(std::move(q));
  }

  // Label image: exactly the particles listed (the marker and untraceable pieces are 0).
  r.labels = s.labels;
  for (std::int32_t& l : r.labels.labels)
    if (l && !kept.count(l)) l = 0;

  std::ostringstream title;
  title << in.photo.filename().string() << ": " << r.particles.size() << " particles";
  if (r.mm_per_px > 0) title << ", " << r.mm_per_px << " mm/px";
  title << ", " << to_string(r.bed.kind) << (r.bed.automatic ? " (auto)" : "");
  r.overlay = draw_overlay(img, items, title.str());
  r.n_removed_border = s.n_removed_border;
  r.n_removed_small = s.n_removed_small;
  r.n_split = s.n_split;
  r.board_found = s.board_found;
  r.threshold = s.threshold;
  return r;
}

}  // namespace shape

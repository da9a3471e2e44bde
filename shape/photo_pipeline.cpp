#include "shape/photo_pipeline.hpp"

#include <cmath>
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
  }
  return "none";
}

namespace {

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
      problem(std::string("scale marker: ") + e.what() +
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
  std::vector<int> pairing;
  if (in.side_view) {
    try {
      const Segmentation ss = segment(read_image(*in.side_view), side_view_settings(st.segment));
      std::vector<double> px, sx;
      for (const auto& p : s.particles) px.push_back(p.centroid_px.x());
      for (const auto& p : ss.particles) {
        side.push_back(measure_side_view(p.outline_px));
        sx.push_back(side.back().centroid_x_px);
      }
      pairing = pair_by_x_order(px, sx);
      r.side_view_used = true;
    } catch (const std::exception& e) {
      r.problems.push_back(in.side_view->string() + ": side view not used: " + e.what());
      side.clear();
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

#include "shape/segment.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <stdexcept>
#include <string>

namespace shape {

void validate(const SegmentSettings& s) {
  auto bad = [](const std::string& field, double v, const std::string& rule) {
    throw std::invalid_argument("segmentation setting " + field + " = " + std::to_string(v) + ": " +
                                rule);
  };
  if (s.adaptive_block_px < 3 || s.adaptive_block_px % 2 == 0)
    bad("adaptive_block_px", s.adaptive_block_px, "must be odd and >= 3");
  if (!(s.lightness_weight > 0)) bad("lightness_weight", s.lightness_weight, "must be > 0");
  if (s.opening_radius_px < 0) bad("opening_radius_px", s.opening_radius_px, "must be >= 0");
  if (!(s.min_area_px >= 0)) bad("min_area_px", s.min_area_px, "must be >= 0");
  if (s.support_rim_px < 0) bad("support_rim_px", s.support_rim_px, "must be >= 0");
  if (s.background_margin_px < 0)
    bad("background_margin_px", s.background_margin_px, "must be >= 0");
  if (!(s.split_neck_ratio > 0 && s.split_neck_ratio <= 1))
    bad("split_neck_ratio", s.split_neck_ratio, "must be in (0, 1]");
  if (!(s.smoothing_sigma_px >= 0)) bad("smoothing_sigma_px", s.smoothing_sigma_px, "must be >= 0");
}

SegmentSettings side_view_settings(SegmentSettings s) {
  s.opening_radius_px = std::min(s.opening_radius_px, 1);
  s.min_area_px = std::min(s.min_area_px, 40.0);
  return s;
}

namespace {

// Dominant colour: mode of a coarse L*a*b* histogram of a subsample, refined by the mean of
// the pixels in the modal bin.
cv::Vec3f dominant_colour(const cv::Mat& lab) {
  const int step = std::max(1, std::max(lab.cols, lab.rows) / 256);
  constexpr double kBinL = 8, kBinAB = 6;
  std::map<std::array<int, 3>, std::pair<int, cv::Vec3d>> bins;
  for (int y = 0; y < lab.rows; y += step)
    for (int x = 0; x < lab.cols; x += step) {
      const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
      const std::array<int, 3> key{static_cast<int>(std::floor(v[0] / kBinL)),
                                   static_cast<int>(std::floor(v[1] / kBinAB)),
                                   static_cast<int>(std::floor(v[2] / kBinAB))};
      auto& b = bins[key];
      ++b.first;
      b.second += cv::Vec3d(v[0], v[1], v[2]);
    }
  const auto best = std::max_element(bins.begin(), bins.end(), [](const auto& a, const auto& b) {
    return a.second.first < b.second.first;
  });
  const cv::Vec3d m = best->second.second / best->second.first;
  return cv::Vec3f(static_cast<float>(m[0]), static_cast<float>(m[1]), static_cast<float>(m[2]));
}

// Opponent axes of encoded RGB scaled to 0..100: lightness, red - green, red + green - 2 blue.
// Orthonormal, so distances are those of RGB when lightness_weight = 1.
cv::Mat opponent_rgb(const cv::Mat& bgr) {
  cv::Mat rgb, opp;
  bgr.convertTo(rgb, CV_32FC3, 100.0 / 255.0);
  const float r3 = 1 / std::sqrt(3.f), r2 = 1 / std::sqrt(2.f), r6 = 1 / std::sqrt(6.f);
  const cv::Matx33f m(r3, r3, r3,  // from B, G, R
                      0, -r2, r2,  //
                      -2 * r6, r6, r6);
  cv::transform(rgb, opp, m);
  return opp;
}

// kBackgroundHue on opponent_rgb(): the background's chroma c_b (channels 1, 2) against the
// pixel's c_p along u = c_b / |c_b|: d = u . (c_b - c_p) = |c_b| - u . c_p, clipped at 0
// (pixels more saturated in the background's hue than the background are background).
cv::Mat hue_deficit(const cv::Mat& opp, const cv::Mat& bg) {
  cv::Mat d(opp.size(), CV_32F);
  for (int y = 0; y < opp.rows; ++y) {
    const cv::Vec3f* p = opp.ptr<cv::Vec3f>(y);
    const cv::Vec3f* b = bg.ptr<cv::Vec3f>(y);
    float* o = d.ptr<float>(y);
    for (int x = 0; x < opp.cols; ++x) {
      const float n = std::max(1e-6f, std::hypot(b[x][1], b[x][2]));
      o[x] = std::max(0.f, n - (b[x][1] * p[x][1] + b[x][2] * p[x][2]) / n);
    }
  }
  return d;
}

cv::Mat colour_distance(const cv::Mat& lab, const cv::Mat& bg, double wl, ColourSpace space) {
  if (space == ColourSpace::kBackgroundHue) return hue_deficit(lab, bg);
  cv::Mat d(lab.size(), CV_32F);
  const float w = static_cast<float>(wl);
  for (int y = 0; y < lab.rows; ++y) {
    const cv::Vec3f* p = lab.ptr<cv::Vec3f>(y);
    const cv::Vec3f* b = bg.ptr<cv::Vec3f>(y);
    float* o = d.ptr<float>(y);
    for (int x = 0; x < lab.cols; ++x) {
      const float dl = p[x][0] - b[x][0], da = p[x][1] - b[x][1], db = p[x][2] - b[x][2];
      o[x] = std::sqrt(w * dl * dl + da * da + db * db);
    }
  }
  return d;
}

// Quadratic surface per channel fitted to the background pixels (least squares).
cv::Mat fit_background(const cv::Mat& lab, const cv::Mat& is_bg) {
  const int step = std::max(1, std::max(lab.cols, lab.rows) / 200);
  const double sx = 2.0 / lab.cols, sy = 2.0 / lab.rows;
  std::vector<std::array<double, 6>> rows;
  std::vector<cv::Vec3f> vals;
  for (int y = 0; y < lab.rows; y += step)
    for (int x = 0; x < lab.cols; x += step)
      if (is_bg.at<std::uint8_t>(y, x)) {
        const double u = x * sx - 1, v = y * sy - 1;
        rows.push_back({1, u, v, u * u, u * v, v * v});
        vals.push_back(lab.at<cv::Vec3f>(y, x));
      }
  if (rows.size() < 50) return cv::Mat();
  Eigen::MatrixXd A(rows.size(), 6);
  Eigen::MatrixXd B(rows.size(), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int j = 0; j < 6; ++j) A(i, j) = rows[i][j];
    for (int c = 0; c < 3; ++c) B(i, c) = vals[i][c];
  }
  const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(B);
  // The surface is smooth: evaluate it on a coarse grid and interpolate.
  constexpr int kCoarse = 8;
  const int cw = std::max(2, lab.cols / kCoarse + 1), ch = std::max(2, lab.rows / kCoarse + 1);
  cv::Mat coarse(ch, cw, CV_32FC3);
  for (int j = 0; j < ch; ++j) {
    cv::Vec3f* o = coarse.ptr<cv::Vec3f>(j);
    const double v = (j * (lab.rows - 1.0) / (ch - 1)) * sy - 1;
    for (int i = 0; i < cw; ++i) {
      const double u = (i * (lab.cols - 1.0) / (cw - 1)) * sx - 1;
      const double basis[6] = {1, u, v, u * u, u * v, v * v};
      for (int c = 0; c < 3; ++c) {
        double acc = 0;
        for (int k = 0; k < 6; ++k) acc += basis[k] * coef(k, c);
        o[i][c] = static_cast<float>(acc);
      }
    }
  }
  cv::Mat bg;
  cv::resize(coarse, bg, lab.size(), 0, 0, cv::INTER_LINEAR);
  return bg;
}

// Otsu threshold of a float image over the pixels where mask != 0 (256 bins up to the 99.9th
// percentile).
double otsu_threshold(const cv::Mat& d, const cv::Mat& mask) {
  // Upper end of the histogram: the 99.9th percentile of a subsample.
  std::vector<float> v;
  const int step = 3;
  for (int y = 0; y < d.rows; y += step)
    for (int x = 0; x < d.cols; x += step)
      if (mask.empty() || mask.at<std::uint8_t>(y, x)) v.push_back(d.at<float>(y, x));
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(0.999 * v.size()));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  const double hi = std::max(1e-6, static_cast<double>(v[k]));
  std::vector<double> hist(256, 0.0);
  double total = 0;
  for (int y = 0; y < d.rows; ++y) {
    const float* row = d.ptr<float>(y);
    for (int x = 0; x < d.cols; ++x)
      if (mask.empty() || mask.at<std::uint8_t>(y, x)) {
        // Clamp before the cast: hi comes from a subsample, so an unsampled pixel may lie far
        // above it (and a distance over 1e-6 x 2^31 would overflow int).
        hist[static_cast<int>(std::min(255.0, row[x] / hi * 255.0))] += 1;
        total += 1;
      }
  }
  double sum = 0;
  for (int i = 0; i < 256; ++i) sum += i * hist[i];
  double w0 = 0, sum0 = 0, best = -1;
  int best_i = 0;
  for (int i = 0; i < 256; ++i) {
    w0 += hist[i];
    if (w0 == 0 || w0 == total) continue;
    sum0 += i * hist[i];
    const double m0 = sum0 / w0, m1 = (sum - sum0) / (total - w0);
    const double between = w0 * (total - w0) * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      best_i = i;
    }
  }
  return (best_i + 1) * hi / 255.0;
}

// Fraction of the clear background that must remain beyond background_margin_px for the
// lighting fit to use only that (a crowded photo falls back to all clear background).
constexpr double kMinOpenBackground = 0.05;

// Fills background not reachable from the photo's edge; background_connectivity 4 suits
// 8-connected particles, 8 suits 4-connected ones (one-pixel diagonal gaps stay open).
void fill_holes(cv::Mat& mask, int background_connectivity = 4) {
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::Mat flood = padded.clone();
  cv::floodFill(flood, cv::Point(0, 0), 255, nullptr, cv::Scalar(), cv::Scalar(),
                background_connectivity);
  cv::Mat holes = ~flood;
  padded |= holes;
  mask = padded(cv::Rect(1, 1, mask.cols, mask.rows)).clone();
}

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

// Splits one connected component (crop mask, 255 inside) into pieces: marker flooding of the
// distance transform from its local maxima, then re-merging across wide necks. Returns a label
// crop (0 outside, 1..k pieces) and the number of pieces.
int split_component(const cv::Mat& mask, double neck_ratio, cv::Mat& pieces) {
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat dil;
  cv::dilate(dist, dil, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  cv::Mat peaks = (dist >= dil - 1e-4f) & (dist > 1.0f) & mask;
  cv::Mat markers;
  const int n_markers = cv::connectedComponents(peaks, markers, 8, CV_32S) - 1;
  pieces = cv::Mat::zeros(mask.size(), CV_32S);
  if (n_markers <= 1) {
    pieces.setTo(1, mask);
    return 1;
  }
  // Flood from the markers in order of decreasing distance (highest first).
  struct Item {
    float d;
    long order;
    int idx, label;
    bool operator<(const Item& o) const { return d < o.d || (d == o.d && order > o.order); }
  };
  std::priority_queue<Item> q;
  long order = 0;
  const int w = mask.cols, h = mask.rows;
  auto push_nbrs = [&](int x, int y, int lab) {
    static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      if (!mask.at<std::uint8_t>(ny, nx) || pieces.at<int>(ny, nx)) continue;
      q.push({dist.at<float>(ny, nx), order++, ny * w + nx, lab});
    }
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (const int m = markers.at<int>(y, x); m > 0) pieces.at<int>(y, x) = m;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (const int m = markers.at<int>(y, x); m > 0) push_nbrs(x, y, m);
  while (!q.empty()) {
    const Item it = q.top();
    q.pop();
    const int x = it.idx % w, y = it.idx / w;
    if (pieces.at<int>(y, x)) continue;
    pieces.at<int>(y, x) = it.label;
    push_nbrs(x, y, it.label);
  }
  // Peaks and saddles (highest min-distance across a shared edge) between pieces.
  std::vector<double> peak(n_markers + 1, 0.0);
  std::map<std::pair<int, int>, double> saddle;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int a = pieces.at<int>(y, x);
      if (!a) continue;
      peak[a] = std::max(peak[a], static_cast<double>(dist.at<float>(y, x)));
      for (auto [nx, ny] : {std::pair{x + 1, y}, std::pair{x, y + 1}}) {
        if (nx >= w || ny >= h) continue;
        const int b = pieces.at<int>(ny, nx);
        if (!b || b == a) continue;
        const double s = std::min(dist.at<float>(y, x), dist.at<float>(ny, nx));
        auto key = std::minmax(a, b);
        auto [itr, inserted] = saddle.emplace(key, s);
        if (!inserted) itr->second = std::max(itr->second, s);
      }
    }
  std::vector<int> parent(n_markers + 1);
  std::iota(parent.begin(), parent.end(), 0);
  for (;;) {
    // Current graph between roots.
    std::map<std::pair<int, int>, double> rs;
    for (const auto& [key, s] : saddle) {
      const int a = find_root(parent, key.first), b = find_root(parent, key.second);
      if (a == b) continue;
      auto k2 = std::minmax(a, b);
      auto [itr, inserted] = rs.emplace(k2, s);
      if (!inserted) itr->second = std::max(itr->second, s);
    }
    double best = neck_ratio;
    std::pair<int, int> pick{0, 0};
    for (const auto& [key, s] : rs) {
      const double r = s / std::max(1e-9, std::min(peak[key.first], peak[key.second]));
      if (r > best) {
        best = r;
        pick = key;
      }
    }
    if (!pick.first) break;
    parent[pick.second] = pick.first;
    peak[pick.first] = std::max(peak[pick.first], peak[pick.second]);
  }
  std::vector<int> relabel(n_markers + 1, 0);
  int n = 0;
  for (int m = 1; m <= n_markers; ++m) {
    const int r = find_root(parent, m);
    if (!relabel[r]) relabel[r] = ++n;
    relabel[m] = relabel[r];
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (int& p = pieces.at<int>(y, x); p) p = relabel[p];
  return n;
}

// Sub-pixel outline of the piece `id` of `labels`, traced at `level` in `field`, inside the
// piece's 2-pixel neighbourhood that belongs to no other piece.
Outline trace_piece(const cv::Mat& field, const cv::Mat& labels, int id, const cv::Rect& box,
                    double level) {
  const int m = 3;
  const cv::Rect r =
      (box + cv::Size(2 * m, 2 * m) - cv::Point(m, m)) & cv::Rect(0, 0, field.cols, field.rows);
  const cv::Mat lab = labels(r);
  cv::Mat mine = (lab == id);
  cv::Mat others = (lab != id) & (lab != 0);
  cv::Mat allowed, core;
  cv::dilate(mine, allowed, cv::Mat(), cv::Point(-1, -1), 2);
  allowed &= ~others;
  cv::erode(mine, core, cv::Mat(), cv::Point(-1, -1), 1);
  std::vector<float> v(static_cast<std::size_t>(r.area()));
  const float hi = static_cast<float>(level) + 1.0f;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      float f = field.at<float>(y + r.y, x + r.x);
      if (!allowed.at<std::uint8_t>(y, x)) f = 0;
      if (core.at<std::uint8_t>(y, x)) f = std::max(f, hi);
      v[static_cast<std::size_t>(y) * r.width + x] = f;
    }
  Outline o = largest_iso_contour(v, r.width, r.height, level);
  if (o.rows() > 0) {
    o.col(0).array() += r.x;
    o.col(1).array() += r.y;
  }
  return o;
}

// Components of fg -> pieces (watershed split) -> pieces dropped at the border / support rim
// or below min_area_px -> outlines traced at `level` in `field`; fills out.particles, labels
// and the counters.
void pieces_to_particles(const cv::Mat& fg, const cv::Mat& support, const cv::Mat& d, double t,
                         const SegmentSettings& s, Segmentation& out, int connectivity = 8) {
  // Components -> pieces (split), in one label image.
  cv::Mat cc, stats, cents;
  const int n_cc = cv::connectedComponentsWithStats(fg, cc, stats, cents, connectivity, CV_32S);
  cv::Mat labels = cv::Mat::zeros(fg.size(), CV_32S);
  int next = 0;
  std::vector<bool> split_flag{false};
  for (int i = 1; i < n_cc; ++i) {
    const cv::Rect box(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    if (stats.at<int>(i, cv::CC_STAT_AREA) < s.min_area_px) {
      ++out.n_removed_small;
      continue;
    }
    const cv::Rect pbox =
        (box + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, fg.cols, fg.rows);
    cv::Mat comp = (cc(pbox) == i);
    cv::Mat pieces;
    int k = 1;
    if (s.split_touching) {
      k = split_component(comp, s.split_neck_ratio, pieces);
    } else {
      pieces = cv::Mat::zeros(comp.size(), CV_32S);
      pieces.setTo(1, comp);
    }
    cv::Mat dst = labels(pbox);
    for (int y = 0; y < pieces.rows; ++y)
      for (int x = 0; x < pieces.cols; ++x)
        if (const int p = pieces.at<int>(y, x)) dst.at<int>(y, x) = next + p;
    for (int p = 0; p < k; ++p) split_flag.push_back(k > 1);
    out.n_split += k - 1;
    next += k;
  }

  // Drop pieces touching the border/rim or too small; renumber the rest 1..n.
  cv::Mat outside = ~support;
  cv::dilate(outside, outside, cv::Mat());
  outside.row(0).setTo(255);
  outside.row(outside.rows - 1).setTo(255);
  outside.col(0).setTo(255);
  outside.col(outside.cols - 1).setTo(255);
  std::vector<int> count(next + 1, 0);
  std::vector<bool> at_border(next + 1, false);
  std::vector<cv::Rect> boxes(next + 1);
  std::vector<bool> has_box(next + 1, false);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (!l) continue;
      ++count[l];
      if (outside.at<std::uint8_t>(y, x)) at_border[l] = true;
      if (!has_box[l]) {
        boxes[l] = cv::Rect(x, y, 1, 1);
        has_box[l] = true;
      } else {
        boxes[l] |= cv::Rect(x, y, 1, 1);
      }
    }
  std::vector<int> new_id(next + 1, 0);
  int n_keep = 0;
  for (int l = 1; l <= next; ++l) {
    if (s.remove_border && at_border[l]) {
      ++out.n_removed_border;
      continue;
    }
    if (count[l] < s.min_area_px) {
      ++out.n_removed_small;
      continue;
    }
    new_id[l] = ++n_keep;
  }
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (int& l = labels.at<int>(y, x); l) l = new_id[l];

  cv::Mat dist;
  for (int l = 1; l <= next; ++l) {
    const int id = new_id[l];
    if (!id) continue;
    DetectedParticle p;
    p.id = id;
    p.pixel_count = count[l];
    p.was_split = split_flag[l];
    Outline o = trace_piece(d, labels, id, boxes[l], t);
    if (o.rows() < 3) continue;
    o = smooth_gaussian(o, s.smoothing_sigma_px);
    p.outline_px = o;
    p.area_px = area(o);
    p.centroid_px = centroid(o);
    const cv::Rect r =
        (boxes[l] + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, fg.cols, fg.rows);
    cv::Mat mine = (labels(r) == id);
    cv::distanceTransform(mine, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    double mx = 0;
    cv::minMaxLoc(dist, nullptr, &mx);
    p.inscribed_radius_px = std::max(0.0, mx - 0.5);
    out.particles.push_back(std::move(p));
  }
  out.labels.width = labels.cols;
  out.labels.height = labels.rows;
  out.labels.labels.assign(labels.ptr<int>(), labels.ptr<int>() + labels.total());
}

/// The image as a BGR cv::Mat (a view when it is already 3-channel, a copy from grey).
/// \throws std::invalid_argument naming `who` for an empty image.
cv::Mat bgr_of(const Image& image, const char* who) {
  if (image.width <= 0 || image.height <= 0 || image.data.empty())
    throw std::invalid_argument(std::string(who) + ": empty image");
  const int type = image.channels == 1 ? CV_8UC1 : CV_8UC3;
  cv::Mat m(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()));
  if (image.channels == 1) cv::cvtColor(m.clone(), m, cv::COLOR_GRAY2BGR);
  return m;
}

}  // namespace

Segmentation segment(const Image& image, const SegmentSettings& s) {
  validate(s);
  cv::Mat bgr = bgr_of(image, "segment");
  // Encoded RGB as stored (opponent axes): a pixel mixing particle and background is a linear
  // mix of the two colours here, so distances grow linearly with the covered fraction. The
  // choice of space needs only the dominant colours, taken on a subsample.
  const double f = std::min(1.0, 256.0 / std::max(bgr.cols, bgr.rows));
  cv::Mat sample, sample_f32, sample_lab;
  cv::resize(bgr, sample, cv::Size(), f, f, cv::INTER_NEAREST);
  sample.convertTo(sample_f32, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(sample_f32, sample_lab, cv::COLOR_BGR2Lab);

  Segmentation out;
  const cv::Vec3f bg_cie = dominant_colour(sample_lab);
  out.background_lab = {bg_cie[0], bg_cie[1], bg_cie[2]};
  const cv::Vec3f bg_opp = dominant_colour(opponent_rgb(sample));
  ColourSpace space = s.colour_space;
  if (space == ColourSpace::kAuto)
    space = std::hypot(bg_opp[1], bg_opp[2]) >= kSaturatedBackground ? ColourSpace::kBackgroundHue
                                                                     : ColourSpace::kLab;
  out.colour_space = space;
  cv::Mat lab;
  if (space == ColourSpace::kLab) {
    cv::Mat f32;
    bgr.convertTo(f32, CV_32FC3, 1.0 / 255.0);
    cv::cvtColor(f32, lab, cv::COLOR_BGR2Lab);
  } else {
    lab = opponent_rgb(bgr);
  }
  const cv::Vec3f bg0 = space == ColourSpace::kLab ? bg_cie : bg_opp;
  cv::Mat bg(lab.size(), CV_32FC3, cv::Scalar(bg0[0], bg0[1], bg0[2]));
  cv::Mat d = colour_distance(lab, bg, s.lightness_weight, space);
  double t = otsu_threshold(d, cv::Mat());
  if (s.flatten_lighting) {
    for (int iter = 0; iter < 2; ++iter) {
      // Fit only to clear, open background: below half the threshold and away from anything
      // above it. Next to a particle the background lies in its penumbra and contact shadow
      // (on the red board, 3-6 px from a pebble: 15 % darker and less saturated than 25-40 px
      // away); fitted there, the surface would sag where particles are dense and move every
      // edge inwards.
      cv::Mat is_bg = d < 0.5 * t;
      if (s.background_margin_px > 0) {
        cv::Mat away;  // distance to the nearest pixel above the threshold [px]
        cv::distanceTransform(d <= t, away, cv::DIST_L2, 3);
        const cv::Mat open = is_bg & (away > s.background_margin_px);
        if (cv::countNonZero(open) >= kMinOpenBackground * cv::countNonZero(is_bg)) is_bg = open;
      }
      cv::Mat fitted = fit_background(lab, is_bg);
      if (fitted.empty()) break;
      bg = fitted;
      d = colour_distance(lab, bg, s.lightness_weight, space);
      t = otsu_threshold(d, cv::Mat());
    }
  }
  cv::Mat fg;
  if (s.threshold == ThresholdMethod::kOtsu) {
    fg = d > t;
  } else {
    cv::Mat d8;
    d.convertTo(d8, CV_8U, 255.0 / std::max(1e-6, 3 * t));
    cv::adaptiveThreshold(d8, fg, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY,
                          s.adaptive_block_px, s.adaptive_offset * 255.0 / std::max(1e-6, 3 * t));
    fg &= (d > 0.5 * t);
  }
  out.threshold = t;

  // Support: the largest background region, or its convex hull if that is a board.
  cv::Mat support(fg.size(), CV_8U, cv::Scalar(255));
  {
    cv::Mat bgmask = ~fg, cc, stats, cents;
    const int n = cv::connectedComponentsWithStats(bgmask, cc, stats, cents, 8, CV_32S);
    int best = 0, best_area = 0;
    for (int i = 1; i < n; ++i)
      if (stats.at<int>(i, cv::CC_STAT_AREA) > best_area) {
        best_area = stats.at<int>(i, cv::CC_STAT_AREA);
        best = i;
      }
    if (best) {
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(cc == best, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      std::vector<cv::Point> pts, hull;
      for (const auto& c : contours) pts.insert(pts.end(), c.begin(), c.end());
      cv::convexHull(pts, hull);
      if (cv::contourArea(hull) < 0.9 * fg.total()) {
        support.setTo(0);
        cv::fillConvexPoly(support, hull, cv::Scalar(255));
        if (s.support_rim_px > 0)
          cv::erode(
              support, support,
              cv::getStructuringElement(
                  cv::MORPH_ELLIPSE, cv::Size(2 * s.support_rim_px + 1, 2 * s.support_rim_px + 1)));
        out.board_found = true;
      }
    }
  }
  fg &= support;
  if (s.opening_radius_px > 0)
    cv::morphologyEx(
        fg, fg, cv::MORPH_OPEN,
        cv::getStructuringElement(
            cv::MORPH_ELLIPSE, cv::Size(2 * s.opening_radius_px + 1, 2 * s.opening_radius_px + 1)));
  fill_holes(fg);

  // Statistics for the bed test (shape/bed.hpp), over the support.
  {
    const double n_support = std::max(1, cv::countNonZero(support));
    cv::Mat away;  // distance to the nearest foreground pixel [px]
    cv::distanceTransform(~fg, away, cv::DIST_L2, 3);
    const double reach = kOpenBackgroundReach * std::min(fg.cols, fg.rows);
    out.foreground_fraction = cv::countNonZero(fg & support) / n_support;
    const cv::Mat open_bg = (away > reach) & support;
    out.open_background_fraction = cv::countNonZero(open_bg) / n_support;
    // Median colour distance of the background (below the threshold, in the support) over
    // the threshold, from a 64-bin histogram.
    std::vector<double> hist(64, 0);
    double n_bg = 0;
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x)
        if (support.at<std::uint8_t>(y, x) && !fg.at<std::uint8_t>(y, x)) {
          const double r = std::clamp(d.at<float>(y, x) / std::max(1e-9, t), 0.0, 0.999);
          hist[static_cast<std::size_t>(r * 64)] += 1;
          n_bg += 1;
        }
    double acc = 0;
    for (std::size_t k = 0; k < hist.size(); ++k)
      if ((acc += hist[k]) >= 0.5 * n_bg) {
        out.background_spread = (k + 0.5) / 64;
        break;
      }
    // Texture: mean grey gradient over the open background / over the whole support.
    cv::Mat grey, gx, gy, mag;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(grey, CV_32F);
    cv::GaussianBlur(grey, grey, cv::Size(), 1.0);
    cv::Sobel(grey, gx, CV_32F, 1, 0);
    cv::Sobel(grey, gy, CV_32F, 0, 1);
    cv::magnitude(gx, gy, mag);
    const double g_all = cv::mean(mag, support)[0];
    out.background_texture =
        cv::countNonZero(open_bg) > 0 && g_all > 0 ? cv::mean(mag, open_bg)[0] / g_all : 1.0;
  }
  pieces_to_particles(fg, support, d, t, s, out);
  return out;
}

std::vector<DetectedParticle> particles_from_labels(const LabelImage& labels, OutlineMethod method,
                                                    int min_pixels) {
  if (labels.width <= 0 || labels.height <= 0)
    throw std::invalid_argument("particles_from_labels: empty label image");
  const cv::Mat lab(labels.height, labels.width, CV_32S,
                    const_cast<std::int32_t*>(labels.labels.data()));
  std::map<int, cv::Rect> boxes;
  std::map<int, int> count;
  for (int y = 0; y < lab.rows; ++y)
    for (int x = 0; x < lab.cols; ++x) {
      const int l = lab.at<int>(y, x);
      if (l <= 0) continue;
      ++count[l];
      auto [it, inserted] = boxes.emplace(l, cv::Rect(x, y, 1, 1));
      if (!inserted) it->second |= cv::Rect(x, y, 1, 1);
    }
  std::vector<DetectedParticle> out;
  cv::Mat dist;
  for (const auto& [l, box] : boxes) {
    if (count[l] < min_pixels) continue;
    cv::Mat crop;
    cv::copyMakeBorder(lab(box) == l, crop, 2, 2, 2, 2, cv::BORDER_CONSTANT, 0);
    Outline o;
    if (method == OutlineMethod::kPixelCentres) {
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(crop, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      if (contours.empty()) continue;
      const auto& c = *std::max_element(contours.begin(), contours.end(), [](auto& a, auto& b) {
        return std::abs(cv::contourArea(a)) < std::abs(cv::contourArea(b));
      });
      o.resize(static_cast<Eigen::Index>(c.size()), 2);
      for (std::size_t i = 0; i < c.size(); ++i) o.row(i) << c[i].x, c[i].y;
    } else {
      std::vector<float> v(crop.total());
      for (int y = 0; y < crop.rows; ++y)
        for (int x = 0; x < crop.cols; ++x)
          v[y * crop.cols + x] = crop.at<std::uint8_t>(y, x) ? 1.f : 0.f;
      o = largest_iso_contour(v, crop.cols, crop.rows, 0.5);
    }
    if (o.rows() < 3 || area(o) <= 0) {
      if (o.rows() < 3) continue;
    }
    o.col(0).array() += box.x - 2;
    o.col(1).array() += box.y - 2;
    DetectedParticle p;
    p.id = l;
    p.outline_px = o;
    p.pixel_count = count[l];
    p.area_px = area(o);
    p.centroid_px = p.area_px > 0 ? centroid(o) : Eigen::Vector2d(box.x, box.y);
    cv::distanceTransform(crop, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    double mx = 0;
    cv::minMaxLoc(dist, nullptr, &mx);
    p.inscribed_radius_px = std::max(0.0, mx - 0.5);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace shape

// find_block_bar(): the scale of a photo from a scale card's bar of equal light and dark
// blocks (shape/ruler.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "shape/grey_region.hpp"
#include "shape/ruler.hpp"

namespace shape {
namespace {

// A light block: a bright connected component of nearly rectangular shape.
struct Block {
  Eigen::Vector2d centre;
  double area = 0;   // [px^2]
  double along = 0;  // its min-area rectangle's sides [px]
  double across = 0;
};

std::vector<Block> light_blocks(const cv::Mat& grey8, int threshold, double max_area) {
  cv::Mat mask = grey8 > threshold, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 4, CV_32S);
  std::vector<std::vector<cv::Point>> px(n);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (const int l = labels.at<int>(y, x); l > 0) {
        const int a = stats.at<int>(l, cv::CC_STAT_AREA);
        if (a >= 30 && a <= max_area) px[l].push_back({x, y});
      }
  std::vector<Block> out;
  for (int l = 1; l < n; ++l) {
    if (px[l].empty()) continue;
    const cv::RotatedRect r = cv::minAreaRect(px[l]);
    // Pixel squares: the rectangle through the pixel centres is one pixel short each way.
    const double w = r.size.width + 1, h = r.size.height + 1;
    const double fill = px[l].size() / (w * h);
    if (fill < 0.85 || std::max(w, h) > 3 * std::min(w, h)) continue;
    Block b;
    b.centre = {centroids.at<double>(l, 0), centroids.at<double>(l, 1)};
    b.area = static_cast<double>(px[l].size());
    b.along = std::max(w, h);
    b.across = std::min(w, h);
    out.push_back(b);
  }
  return out;
}

// Mean grey along the segment from a to b [0, 255].
double mean_on_segment(const cv::Mat& grey8, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = std::max(2, static_cast<int>(std::ceil((b - a).norm())));
  double sum = 0;
  int k = 0;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (double(i) / n);
    const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
    if (x < 0 || y < 0 || x >= grey8.cols || y >= grey8.rows) continue;
    sum += grey8.at<std::uint8_t>(y, x);
    ++k;
  }
  return k ? sum / k : 255.0;
}

struct Chain {
  std::vector<int> members;  // block indices, in order along the bar
  double period = 0, period_se = 0, residual_rms = 0;
  Eigen::Vector2d axis{1, 0};
};

// The longest run of blocks of one size, equally spaced on a line, with a dark gap between
// each two: grown from every pair of similar blocks one period apart.
Chain best_chain(const std::vector<Block>& b, const cv::Mat& grey8, int threshold) {
  Chain best;
  const int n = static_cast<int>(b.size());
  auto similar = [&](int i, int j) {
    return std::abs(b[i].area - b[j].area) <= 0.3 * std::max(b[i].area, b[j].area);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j || !similar(i, j)) continue;
      const Eigen::Vector2d d = b[j].centre - b[i].centre;
      const double side = std::sqrt(b[i].area);
      // Equal light and dark blocks: centres two block lengths apart.
      if (d.norm() < 1.5 * side || d.norm() > 3.5 * side) continue;
      std::vector<int> chain{i, j};
      // Grow forwards from j and backwards from i by the same step.
      for (int dir : {1, -1}) {
        for (;;) {
          const int last = dir > 0 ? chain.back() : chain.front();
          const Eigen::Vector2d want = b[last].centre + dir * d;
          int hit = -1;
          for (int k = 0; k < n; ++k)
            if (similar(i, k) && (b[k].centre - want).norm() < 0.12 * d.norm()) hit = k;
          if (hit < 0 || std::find(chain.begin(), chain.end(), hit) != chain.end()) break;
          if (dir > 0)
            chain.push_back(hit);
          else
            chain.insert(chain.begin(), hit);
        }
      }
      if (chain.size() < 3 || chain.size() < best.members.size()) continue;
      // Dark between each two: the grey at the gap's middle third below the threshold.
      bool dark = true;
      for (std::size_t k = 0; k + 1 < chain.size() && dark; ++k) {
        const Eigen::Vector2d a = b[chain[k]].centre, c = b[chain[k + 1]].centre;
        dark = mean_on_segment(grey8, a + (c - a) / 3.0, a + 2.0 * (c - a) / 3.0) < threshold;
      }
      if (!dark) continue;
      // Positions along the axis against the index: slope = period.
      const Eigen::Vector2d u = (b[chain.back()].centre - b[chain.front()].centre).normalized();
      const int m = static_cast<int>(chain.size());
      double sk = 0, st = 0, skk = 0, skt = 0;
      std::vector<double> t(m);
      for (int k = 0; k < m; ++k) {
        t[k] = (b[chain[k]].centre - b[chain.front()].centre).dot(u);
        sk += k, st += t[k], skk += double(k) * k, skt += k * t[k];
      }
      const double den = m * skk - sk * sk;
      const double slope = (m * skt - sk * st) / den, icpt = (st - slope * sk) / m;
      double ss = 0;
      for (int k = 0; k < m; ++k) ss += std::pow(t[k] - icpt - slope * k, 2);
      const double rms = std::sqrt(ss / m);
      const double se = m > 2 ? std::sqrt(ss / (m - 2) / (skk - sk * sk / m)) : slope;
      if (chain.size() > best.members.size() ||
          (chain.size() == best.members.size() && rms < best.residual_rms)) {
        best.members = chain;
        best.period = slope;
        best.period_se = se;
        best.residual_rms = rms;
        best.axis = u;
      }
    }
  return best;
}

}  // namespace

RulerMatch find_block_bar(const Image& photo, const RulerSettings& st,
                          std::optional<PixelRect> region) {
  validate(st);
  const auto [grey8, offset] = grey_region(photo, region, "find_block_bar");
  // Light blocks at a ladder of grey thresholds: the card's white is the brightest surface,
  // its bar the darkest, so some threshold separates them whatever the exposure.
  const double max_area = 0.02 * grey8.rows * grey8.cols;
  Chain best;
  std::vector<Block> best_blocks;
  int n_thresholds = 0, most_blocks = 0;
  for (int t = 80; t <= 240; t += 10, ++n_thresholds) {
    std::vector<Block> blocks = light_blocks(grey8, t, max_area);
    most_blocks = std::max(most_blocks, static_cast<int>(blocks.size()));
    Chain c = best_chain(blocks, grey8, t);
    // The period must lie in the searched range.
    if (c.members.empty() || c.period < 2 * st.min_period_px || c.period > 2 * st.max_period_px)
      continue;
    if (c.members.size() > best.members.size() ||
        (c.members.size() == best.members.size() &&
         c.residual_rms / c.period < best.residual_rms / best.period)) {
      best = std::move(c);
      best_blocks = std::move(blocks);
    }
  }
  const int n_periods = best.members.empty() ? 0 : static_cast<int>(best.members.size()) - 1;
  // A bar of blocks must be regular: each centre within max_phase_rms (as a phase: 2 pi per
  // period) of the fitted spacing.
  const double phase_rms = best.period > 0 ? 2 * M_PI * best.residual_rms / best.period : 0;
  if (n_periods < st.min_periods || phase_rms > st.max_phase_rms) {
    std::ostringstream o;
    o << "no bar of light and dark blocks found: " << n_thresholds
      << " grey thresholds tried, up to " << most_blocks << " near-rectangular light blobs";
    if (n_periods > 0)
      o << "; the longest regular run has " << n_periods + 1 << " blocks (" << n_periods
        << " periods of " << best.period << " px, phase RMS " << phase_rms << " rad)";
    o << "; a bar needs >= " << st.min_periods << " periods (" << st.min_periods + 1
      << " light blocks) with phase RMS <= " << st.max_phase_rms << " rad";
    throw std::invalid_argument(o.str());
  }
  RulerMatch m;
  // One period = a light and a dark block = 2 graduations.
  m.period_px = best.period / 2;
  m.period_uncertainty_px = std::max(2 * best.period_se, best.period / (20.0 * n_periods)) / 2;
  m.mm_per_px = st.graduation_mm / m.period_px;
  m.mm_per_px_uncertainty = m.mm_per_px * m.period_uncertainty_px / m.period_px;
  m.n_periods = n_periods;
  m.phase_rms = phase_rms;
  const Block& first = best_blocks[best.members.front()];
  const Block& last = best_blocks[best.members.back()];
  const Eigen::Vector2d u = best.axis, v(-u.y(), u.x());
  m.start_px = first.centre + offset;
  m.end_px = last.centre + offset;
  // The strip: the bar from half a period before the first light block to half a period past
  // the last, three block widths across (the bar and the card's margin beside it); or the card
  // around it, when its extent is given.
  double width = 0;
  for (int k : best.members) width = std::max(width, best_blocks[k].across);
  Eigen::Vector2d a = m.start_px - 0.5 * best.period * u, b = m.end_px + 0.5 * best.period * u;
  Eigen::Vector2d lo = -1.5 * width * v, hi = 1.5 * width * v;
  if (st.card_along_mm > 0 || st.card_near_mm > 0 || st.card_far_mm > 0) {
    // The card's far side: the darker of the two lines card_side_probe_mm from the bar (on
    // the GSA card, its plain bar beside the CM bar; outside it, grains and the gaps between).
    const double px_per_mm = 1 / m.mm_per_px;
    auto line = [&](double sign) {
      const Eigen::Vector2d off = sign * st.card_side_probe_mm * px_per_mm * v;
      return mean_on_segment(grey8, first.centre + off, last.centre + off);
    };
    const double far_sign = line(1) <= line(-1) ? 1 : -1;
    const double along = std::max(st.card_along_mm * px_per_mm, 0.5 * best.period);
    a = m.start_px - along * u;
    b = m.end_px + along * u;
    const double near_px = std::max(st.card_near_mm * px_per_mm, 1.5 * width),
                 far_px = std::max(st.card_far_mm * px_per_mm, 1.5 * width);
    lo = -far_sign * near_px * v;
    hi = far_sign * far_px * v;
  }
  m.strip_px.resize(4, 2);
  m.strip_px.row(0) = (a + lo).transpose();
  m.strip_px.row(1) = (b + lo).transpose();
  m.strip_px.row(2) = (b + hi).transpose();
  m.strip_px.row(3) = (a + hi).transpose();
  return m;
}

}  // namespace shape

// segment_packed(): packed beds by a per-pixel random forest and marker-controlled flooding
// (shape/segment.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "shape/grain_classifier.hpp"
#include "shape/segment.hpp"

namespace shape {

void validate(const PackedBedSettings& s) {
  auto bad = [](const std::string& field, double v, const std::string& rule) {
    throw std::invalid_argument("packed-bed setting " + field + " = " + std::to_string(v) + ": " +
                                rule);
  };
  if (!(s.marker_probability > 0 && s.marker_probability < 1))
    bad("marker_probability", s.marker_probability, "must be in (0, 1)");
  if (!(s.marker_erosion_px >= 0)) bad("marker_erosion_px", s.marker_erosion_px, "must be >= 0");
  if (!(s.split_h_px > 0)) bad("split_h_px", s.split_h_px, "must be > 0");
  if (!(s.grain_margin > -1 && s.grain_margin < 1))
    bad("grain_margin", s.grain_margin, "must be in (-1, 1)");
  if (!(s.edge_weight >= 0 && s.edge_weight <= 1))
    bad("edge_weight", s.edge_weight, "must be in [0, 1]");
  if (!(s.min_mean_interior >= 0 && s.min_mean_interior <= 1))
    bad("min_mean_interior", s.min_mean_interior, "must be in [0, 1]");
  if (s.grow_px < 0 || s.grow_px > 10) bad("grow_px", s.grow_px, "must be in [0, 10]");
  if (!(s.merge_edge_below >= 0 && s.merge_edge_below <= 1))
    bad("merge_edge_below", s.merge_edge_below, "must be in [0, 1]");
  if (!(s.merge_min_solidity >= 0 && s.merge_min_solidity <= 1))
    bad("merge_min_solidity", s.merge_min_solidity, "must be in [0, 1]");
  if (!(s.merge_min_contact >= 0)) bad("merge_min_contact", s.merge_min_contact, "must be >= 0");
  if (!(s.min_rim_edge >= 0 && s.min_rim_edge <= 1))
    bad("min_rim_edge", s.min_rim_edge, "must be in [0, 1]");
  if (!(s.min_area_px >= 0)) bad("min_area_px", s.min_area_px, "must be >= 0");
  if (!(s.smoothing_sigma_px >= 0)) bad("smoothing_sigma_px", s.smoothing_sigma_px, "must be >= 0");
}

namespace {

// Seeds: the interior mask split at its necks. Markers are the h-maxima of the distance
// transform (Soille 2003, sec. 6.3.4): f - R_f(f - h) >= h, with R the reconstruction by
// dilation, kept inside the mask. Returns CV_32S labels 1..n, 0 elsewhere.
cv::Mat seeds(const cv::Mat& interior, double h, int& n) {
  cv::Mat dist;
  cv::distanceTransform(interior, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat rec = dist - h, prev;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  for (int it = 0; it < 10000; ++it) {
    prev = rec.clone();
    cv::dilate(rec, rec, k);
    cv::min(rec, dist, rec);
    if (cv::countNonZero(cv::abs(rec - prev) > 1e-4f) == 0) break;
  }
  cv::Mat top = ((dist - rec) >= (h - 1e-3)) & interior;
  // The background's 0 floods the reconstruction too, so a seed lower than h has no h-maximum:
  // such a seed is its own marker.
  cv::Mat cc;
  const int n_cc = cv::connectedComponents(interior, cc, 8, CV_32S);
  std::vector<bool> has(n_cc, false);
  for (int y = 0; y < cc.rows; ++y)
    for (int x = 0; x < cc.cols; ++x)
      if (top.at<std::uint8_t>(y, x)) has[cc.at<int>(y, x)] = true;
  for (int y = 0; y < cc.rows; ++y)
    for (int x = 0; x < cc.cols; ++x)
      if (const int c = cc.at<int>(y, x); c && !has[c]) top.at<std::uint8_t>(y, x) = 255;
  cv::Mat markers;
  n = cv::connectedComponents(top, markers, 8, CV_32S) - 1;
  return markers;
}

// Marker-controlled flooding in order of rising `cost` through pixels where `open` is set:
// every reachable pixel takes the label of the first seed that reaches it.
void flood(cv::Mat& labels, const cv::Mat& cost, const cv::Mat& open) {
  using Item = std::tuple<float, std::uint32_t, int>;  // cost, age (FIFO on ties), index
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  std::uint32_t age = 0;
  const int w = labels.cols, h = labels.rows;
  int* lab = labels.ptr<int>();
  const float* c = cost.ptr<float>();
  const std::uint8_t* ok = open.ptr<std::uint8_t>();
  for (int i = 0; i < w * h; ++i)
    if (lab[i] > 0) q.emplace(c[i], age++, i);
  while (!q.empty()) {
    const int i = std::get<2>(q.top());
    q.pop();
    const int x = i % w, y = i / w;
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
      const int j = yy * w + xx;
      if (lab[j] != 0 || !ok[j]) continue;
      lab[j] = lab[i];
      q.emplace(std::max(c[j], c[i]), age++, j);
    }
  }
}

// Solidity of a set of pixels: its pixel count over the area of the convex hull of the pixel
// squares (the hull of the pixel centres grown by half a pixel: + perimeter / 2 + 1).
double pixel_solidity(const std::vector<cv::Point>& px) {
  if (px.size() < 3) return 1.0;
  std::vector<cv::Point> hull;
  cv::convexHull(px, hull);
  const double a = cv::contourArea(hull) + cv::arcLength(hull, true) / 2 + 1;
  return std::min(1.0, px.size() / a);
}

// Merges adjacent grains whose shared boundary is weak: of all pairs of 4-adjacent grains, the
// one with the lowest mean P(edge) over the pixel pairs along their common border merges
// first (the border's mean over both sides), as long as that mean is below `edge_below` and
// the union's solidity is at least `min_solidity` and the border at least `min_contact` times
// the smaller grain's equivalent diameter long (in 4-adjacent pixel pairs); the borders of the
// merged grain with its neighbours are the sums of its parts'. A grain split at a neck or at a dark
// streak inside it has a border of interior pixels (low P(edge)) running across it; two grains that
// touch meet along the edge class's ridge over a short contact, and their union is not convex.
// Relabels in place; returns the merges made.
int merge_weak_borders(cv::Mat& labels, int n, const cv::Mat& p_edge, double edge_below,
                       double min_solidity, double min_contact) {
  if (edge_below <= 0 || n < 2) return 0;
  const int w = labels.cols, h = labels.rows;
  struct Border {
    double sum = 0;
    long n = 0;
  };
  // adj[a][b] = the border of grains a and b, kept on both sides.
  std::vector<std::map<int, Border>> adj(n + 1);
  std::vector<std::vector<cv::Point>> px(n + 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int a = labels.at<int>(y, x);
      if (!a) continue;
      px[a].push_back({x, y});
      for (const auto& [dx, dy] : {std::pair{1, 0}, {0, 1}}) {
        const int xx = x + dx, yy = y + dy;
        if (xx >= w || yy >= h) continue;
        const int b = labels.at<int>(yy, xx);
        if (!b || b == a) continue;
        const double p = 0.5 * (p_edge.at<float>(y, x) + p_edge.at<float>(yy, xx));
        for (auto [u, v] : {std::pair{a, b}, {b, a}}) {
          Border& e = adj[u][v];
          e.sum += p;
          ++e.n;
        }
      }
    }
  // Candidates by rising mean P(edge), ties by label pair; an entry is stale when its mean is
  // no longer the border's (the border grew: a newer entry holds it) or a grain is gone.
  using Candidate = std::tuple<double, int, int>;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  auto mean = [](const Border& e) { return e.sum / e.n; };
  for (int a = 1; a <= n; ++a)
    for (const auto& [b, e] : adj[a])
      if (a < b && mean(e) < edge_below) queue.emplace(mean(e), a, b);
  std::vector<int> parent(n + 1);
  for (int i = 0; i <= n; ++i) parent[i] = i;
  int merges = 0;
  std::set<std::pair<int, int>> refused;
  while (!queue.empty()) {
    const auto [m, a, b] = queue.top();
    queue.pop();
    if (parent[a] != a || parent[b] != b || refused.count({a, b})) continue;
    const auto it = adj[a].find(b);
    if (it == adj[a].end() || mean(it->second) != m) continue;
    std::vector<cv::Point> both = px[a];
    both.insert(both.end(), px[b].begin(), px[b].end());
    const double d_small = std::sqrt(4.0 * std::min(px[a].size(), px[b].size()) / CV_PI);
    if (it->second.n < min_contact * d_small || pixel_solidity(both) < min_solidity) {
      refused.insert({a, b});
      continue;
    }
    // b joins a: its pixels, and its borders with every other grain.
    px[a] = std::move(both);
    px[b].clear();
    parent[b] = a;
    ++merges;
    adj[a].erase(b);
    for (const auto& [c, e] : adj[b]) {
      if (c == a) continue;
      Border& ac = adj[a][c];
      ac.sum += e.sum;
      ac.n += e.n;
      adj[c].erase(b);
      adj[c][a] = ac;
    }
    adj[b].clear();
    // Every border of the grown grain is tried again: the union may now pass the solidity test.
    for (const auto& [c, e] : adj[a]) {
      const std::pair<int, int> k{std::min(a, c), std::max(a, c)};
      refused.erase(k);
      if (mean(e) < edge_below) queue.emplace(mean(e), k.first, k.second);
    }
  }
  auto root = [&](int l) {
    while (parent[l] != l) l = parent[l];
    return l;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (int& l = labels.at<int>(y, x); l) l = root(l);
  return merges;
}

}  // namespace

Segmentation segment_packed(const Image& image, const PackedBedSettings& s) {
  validate(s);
  const PixelProbabilities p = classify_pixels(image, s.model);
  const int w = p.width, h = p.height;
  const cv::Mat p_int(h, w, CV_32F, const_cast<float*>(p.interior.data()));
  const cv::Mat p_mat(h, w, CV_32F, const_cast<float*>(p.matrix.data()));
  const cv::Mat p_edge(h, w, CV_32F, const_cast<float*>(p.edge.data()));

  cv::Mat interior = p_int > s.marker_probability;
  if (s.marker_erosion_px > 0) {
    const int r = static_cast<int>(std::lround(s.marker_erosion_px));
    cv::erode(interior, interior,
              cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  }
  int n = 0;
  cv::Mat labels = seeds(interior, s.split_h_px, n);
  const cv::Mat open = (p_int + s.edge_weight * p_edge - p_mat) >= s.grain_margin;
  flood(labels, p_edge, open);
  // The edge class straddles the outline and flooding stops at its inner half: each grain
  // then takes grow_px rings of the unclaimed pixels next to it (never another grain's).
  for (int ring = 0; ring < s.grow_px; ++ring) {
    const cv::Mat before = labels.clone();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (before.at<int>(y, x)) continue;
        int g = 0;
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const int m = before.at<int>(yy, xx);
          if (m && g && m != g) {
            g = -1;
            break;
          }
          if (m && !g) g = m;
        }
        if (g > 0) labels.at<int>(y, x) = g;
      }
  }

  const int n_merged = merge_weak_borders(labels, n, p_edge, s.merge_edge_below,
                                          s.merge_min_solidity, s.merge_min_contact);

  // Per grain: area, mean P(interior), border contact; fill the holes each one encloses.
  std::vector<double> n_px(n + 1, 0), sum_int(n + 1, 0), rim_px(n + 1, 0), rim_edge(n + 1, 0);
  std::vector<bool> at_border(n + 1, false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = labels.at<int>(y, x);
      if (!l) continue;
      n_px[l] += 1;
      sum_int[l] += p_int.at<float>(y, x);
      // The rim: the grain's pixels next to a pixel that is not the grain's (photo edge aside).
      bool rim = false;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int xx = x + dx, yy = y + dy;
        if (xx >= 0 && yy >= 0 && xx < w && yy < h && labels.at<int>(yy, xx) != l) rim = true;
      }
      if (rim) {
        rim_px[l] += 1;
        // P(edge) on the rim and one pixel outward (the edge class straddles the outline).
        float e = p_edge.at<float>(y, x);
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < w && yy < h && labels.at<int>(yy, xx) != l)
            e = std::max(e, p_edge.at<float>(yy, xx));
        }
        rim_edge[l] += e;
      }
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1) at_border[l] = true;
    }
  Segmentation out;
  out.n_merged = n_merged;
  std::vector<int> new_id(n + 1, 0);
  int kept = 0;
  for (int l = 1; l <= n; ++l) {
    if (n_px[l] <= 0) continue;
    if (s.remove_border && at_border[l]) {
      ++out.n_removed_border;
      continue;
    }
    if (n_px[l] < s.min_area_px || sum_int[l] / n_px[l] < s.min_mean_interior ||
        (rim_px[l] > 0 && rim_edge[l] / rim_px[l] < s.min_rim_edge)) {
      ++out.n_removed_small;
      continue;
    }
    new_id[l] = ++kept;
  }
  LabelImage li;
  li.width = w;
  li.height = h;
  li.labels.resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      li.labels[static_cast<std::size_t>(y) * w + x] = new_id[labels.at<int>(y, x)];
  // Holes (matrix pixels enclosed by one grain) belong to it.
  {
    cv::Mat lab(h, w, CV_32S, li.labels.data());
    cv::Mat bg = lab == 0, cc;
    const int n_cc = cv::connectedComponents(bg, cc, 4, CV_32S);
    std::vector<int> owner(n_cc, 0);  // 0 unknown, -1 several / border, else the grain
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int c = cc.at<int>(y, x);
        if (!c || owner[c] < 0) continue;
        if (x == 0 || y == 0 || x == w - 1 || y == h - 1) {
          owner[c] = -1;
          continue;
        }
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int g = lab.at<int>(y + dy, x + dx);
          if (!g) continue;
          if (owner[c] == 0)
            owner[c] = g;
          else if (owner[c] != g)
            owner[c] = -1;
        }
      }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (const int c = cc.at<int>(y, x); c && owner[c] > 0) lab.at<int>(y, x) = owner[c];
  }
  out.particles = particles_from_labels(li, OutlineMethod::kSubpixel, 3);
  for (DetectedParticle& d : out.particles) {
    if (s.smoothing_sigma_px > 0)
      d.outline_px = smooth_gaussian(d.outline_px, s.smoothing_sigma_px);
    d.area_px = area(d.outline_px);
    d.centroid_px = centroid(d.outline_px);
  }
  out.labels = std::move(li);
  return out;
}

}  // namespace shape

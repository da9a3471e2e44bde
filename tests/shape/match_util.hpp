#pragma once
// Matching detections to ground-truth label images, and a small CSV reader, for the tests.
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "shape/image.hpp"

namespace shape::test {

/// For every truth label: the detection label with the largest overlap and the IoU.
struct Match {
  int truth = 0, detection = 0;
  double iou = 0;
};

inline std::vector<Match> match_labels(const LabelImage& truth, const LabelImage& det) {
  std::map<int, long> nt, nd;
  std::map<std::pair<int, int>, long> both;
  for (std::size_t i = 0; i < truth.labels.size(); ++i) {
    const int t = truth.labels[i], d = det.labels[i];
    if (t > 0) ++nt[t];
    if (d > 0) ++nd[d];
    if (t > 0 && d > 0) ++both[{t, d}];
  }
  std::map<int, Match> best;
  for (const auto& [key, n] : both) {
    const double iou = double(n) / (nt[key.first] + nd[key.second] - n);
    Match& m = best[key.first];
    if (iou > m.iou) m = {key.first, key.second, iou};
  }
  std::vector<Match> out;
  for (const auto& [t, n] : nt) {
    (void)n;
    out.push_back(best.count(t) ? best[t] : Match{t, 0, 0});
  }
  return out;
}

/// Rows of a comma-separated file with a header, as column -> text.
inline std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  std::vector<std::string> head;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l.empty() || l.back() != '\r' ? l : l.substr(0, l.size() - 1));
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(c);
    return v;
  };
  if (!std::getline(in, line)) return rows;
  head = split(line);
  while (std::getline(in, line)) {
    const auto v = split(line);
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < head.size() && i < v.size(); ++i) r[head[i]] = v[i];
    rows.push_back(r);
  }
  return rows;
}

}  // namespace shape::test

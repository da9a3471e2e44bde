#include "shape/ruler.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "shape/grey_region.hpp"

namespace shape {

void validate(const RulerSettings& s) {
  auto bad = [](const char* field, double v, const char* want) {
    std::ostringstream o;
    o << "ruler." << field << " = " << v << ": " << want;
    throw std::invalid_argument(o.str());
  };
  if (!(s.graduation_mm > 0) || !std::isfinite(s.graduation_mm))
    bad("graduation_mm", s.graduation_mm, "must be > 0 [mm]");
  if (s.min_periods < 4) bad("min_periods", s.min_periods, "must be >= 4");
  if (!(s.min_period_px >= 2)) bad("min_period_px", s.min_period_px, "must be >= 2 [px]");
  if (!(s.max_period_px > s.min_period_px) || !std::isfinite(s.max_period_px))
    bad("max_period_px", s.max_period_px, "must be > min_period_px");
  if (!(s.min_peak_ratio > 1)) bad("min_peak_ratio", s.min_peak_ratio, "must be > 1");
  if (!(s.max_phase_rms > 0)) bad("max_phase_rms", s.max_phase_rms, "must be > 0 [rad]");
  if (!(s.min_edge_length_px >= 10))
    bad("min_edge_length_px", s.min_edge_length_px, "must be >= 10 [px]");
  if (!(s.card_along_mm >= 0)) bad("card_along_mm", s.card_along_mm, "must be >= 0 [mm]");
  if (!(s.card_near_mm >= 0)) bad("card_near_mm", s.card_near_mm, "must be >= 0 [mm]");
  if (!(s.card_far_mm >= 0)) bad("card_far_mm", s.card_far_mm, "must be >= 0 [mm]");
  if (!(s.card_side_probe_mm > 0))
    bad("card_side_probe_mm", s.card_side_probe_mm, "must be > 0 [mm]");
}

RulerSettings gsa_card_settings() {
  RulerSettings s;
  s.pattern = RulerPattern::kBlocks;
  s.graduation_mm = 10;
  s.min_periods = 4;
  s.card_along_mm = 52;
  s.card_near_mm = 10;
  s.card_far_mm = 72;
  return s;
}

bool inside_convex_polygon(const Outline& poly, const Eigen::Vector2d& p) {
  const Eigen::Index n = poly.rows();
  if (n < 3) return false;
  int sign = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d a = poly.row(i).transpose();
    const Eigen::Vector2d b = poly.row((i + 1) % n).transpose();
    const double c = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    if (c == 0) continue;
    const int s = c > 0 ? 1 : -1;
    if (sign == 0)
      sign = s;
    else if (s != sign)
      return false;
  }
  return true;
}

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kPad = 4;   // zero padding of the profiles' FFT
constexpr int kBand = 2;  // rows averaged into one band [px]

// Power spectrum |X_k|^2, k in [0, n/2], of a real signal zero-padded to n.
class PowerSpectrum {
 public:
  explicit PowerSpectrum(int n) : n_(n) {
    in_ = static_cast<double*>(fftw_malloc(sizeof(double) * static_cast<std::size_t>(n)));
    out_ = static_cast<fftw_complex*>(
        fftw_malloc(sizeof(fftw_complex) * static_cast<std::size_t>(n / 2 + 1)));
    static std::mutex planner;  // FFTW's planner is not thread-safe; execution is.
    std::lock_guard<std::mutex> lock(planner);
    plan_ = fftw_plan_dft_r2c_1d(n, in_, out_, FFTW_ESTIMATE);
  }
  ~PowerSpectrum() {
    fftw_destroy_plan(plan_);
    fftw_free(in_);
    fftw_free(out_);
  }
  PowerSpectrum(const PowerSpectrum&) = delete;
  PowerSpectrum& operator=(const PowerSpectrum&) = delete;
  int size() const { return n_; }
  // x: the profile, already detrended and windowed (length <= n).
  void operator()(const std::vector<double>& x, std::vector<double>& p) {
    std::fill(in_, in_ + n_, 0.0);
    std::copy(x.begin(), x.end(), in_);
    fftw_execute(plan_);
    p.resize(static_cast<std::size_t>(n_ / 2 + 1));
    for (int k = 0; k <= n_ / 2; ++k) p[k] = out_[k][0] * out_[k][0] + out_[k][1] * out_[k][1];
  }

 private:
  int n_;
  double* in_;
  fftw_complex* out_;
  fftw_plan plan_;
};

// Removes the least-squares line and applies a Hann window.
std::vector<double> detrend_window(const std::vector<double>& x) {
  const std::size_t n = x.size();
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    st += t;
    sx += x[i];
    stt += t * t;
    stx += t * x[i];
  }
  const double dn = static_cast<double>(n);
  const double den = dn * stt - st * st;
  const double b = den > 0 ? (dn * stx - st * sx) / den : 0;
  const double a = (sx - b * st) / dn;
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / (dn - 1));
    y[i] = (x[i] - a - b * static_cast<double>(i)) * w;
  }
  return y;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Index of the largest p[k] in [lo, hi] (clamped).
int argmax(const std::vector<double>& p, int lo, int hi) {
  lo = std::max(lo, 1);
  hi = std::min(hi, static_cast<int>(p.size()) - 2);
  int best = lo;
  for (int k = lo; k <= hi; ++k)
    if (p[k] > p[best]) best = k;
  return best;
}

// Peak power over the median power in [k/2, 2k] (the local spectral floor).
double peak_ratio(const std::vector<double>& p, int k, int lo, int hi) {
  const int a = std::max(lo, k / 2), b = std::min(hi, 2 * k);
  std::vector<double> v(p.begin() + a, p.begin() + b + 1);
  const double m = median_of(v);
  return m > 0 ? p[k] / m : (p[k] > 0 ? 1e12 : 0);
}

// Sub-bin peak position by a parabola through the log power.
double refine_bin(const std::vector<double>& p, int k) {
  const double l0 = std::log(p[k] + 1e-300), lm = std::log(p[k - 1] + 1e-300),
               lp = std::log(p[k + 1] + 1e-300);
  const double den = lm - 2 * l0 + lp;
  const double d = den < 0 ? 0.5 * (lm - lp) / den : 0;
  return k + std::clamp(d, -0.5, 0.5);
}

struct BandPeak {
  double freq = 0;   // [cycles/px]
  double ratio = 0;  // peak over local floor
};

// The band's fundamental: its strongest peak in [lo, hi], moved down to f/d (d = 2..6) when the
// power there is >= 1/4 of it.
BandPeak band_peak(const std::vector<double>& p, int lo, int hi, int n) {
  int k = argmax(p, lo, hi);
  for (int d = 6; d >= 2; --d) {
    const int kd = static_cast<int>(std::lround(static_cast<double>(k) / d));
    if (kd - kPad < lo) continue;
    const int kk = argmax(p, kd - kPad, kd + kPad);
    if (p[kk] >= 0.25 * p[k]) {
      k = kk;
      break;
    }
  }
  BandPeak b;
  b.freq = refine_bin(p, k) / n;
  b.ratio = peak_ratio(p, k, lo, hi);
  return b;
}

struct LineFit {
  double slope = 0, slope_se = 0, rms = 0;
};

// Least-squares line y = a + b x; the slope's standard error from the residuals.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double xm = 0, ym = 0;
  for (std::size_t j = 0; j < n; ++j) xm += x[j], ym += y[j];
  xm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t j = 0; j < n; ++j)
    sxx += (x[j] - xm) * (x[j] - xm), sxy += (x[j] - xm) * (y[j] - ym);
  LineFit r;
  r.slope = sxy / sxx;
  double rss = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double e = y[j] - ym - r.slope * (x[j] - xm);
    rss += e * e;
  }
  r.slope_se = n > 2 ? std::sqrt(rss / static_cast<double>(n - 2) / sxx) : 0;
  r.rms = std::sqrt(rss / static_cast<double>(n));
  return r;
}

struct PhaseFit {
  bool ok = false;
  double freq = 0, freq_se = 0;  // [cycles/px]
  double phase_rms = 0;          // [rad]
  int t0 = 0, t1 = 0;            // stretch [samples]
};

// Demodulates x at f in consecutive windows of >= 3 periods, trims the windows of low
// amplitude at the ends and fits a line to the phase along the rest.
PhaseFit phase_fit(const std::vector<double>& x, double f) {
  PhaseFit r;
  const int n = static_cast<int>(x.size());
  const double n_periods = n * f;
  // >= 3 periods a window when there are >= 12 (harmonics and noise average out), else 1 (a
  // short scale bar of few periods: min_periods decides whether that is enough).
  const int k = n_periods >= 12 ? std::max(3, static_cast<int>(n_periods / 16))
                                : std::max(1, static_cast<int>(n_periods / 4));
  const int w = std::max(4, static_cast<int>(std::lround(k / f)));
  const int m = n / w;
  if (m < 4) return r;
  std::vector<double> amp(m), phase(m), centre(m);
  for (int j = 0; j < m; ++j) {
    double mean = 0;
    for (int i = j * w; i < (j + 1) * w; ++i) mean += x[i];
    mean /= w;
    std::complex<double> z = 0;
    for (int i = j * w; i < (j + 1) * w; ++i)
      z += (x[i] - mean) * std::polar(1.0, -2 * kPi * f * i);
    amp[j] = std::abs(z) / w;
    phase[j] = std::arg(z);
    centre[j] = j * w + 0.5 * (w - 1);
  }
  const double amp_med = median_of(amp);
  int best_a = 0, best_len = 0;
  for (int j = 0; j < m;) {
    if (amp[j] < 0.25 * amp_med) {
      ++j;
      continue;
    }
    int e = j;
    while (e < m && amp[e] >= 0.25 * amp_med) ++e;
    if (e - j > best_len) best_len = e - j, best_a = j;
    j = e;
  }
  if (best_len < 4) return r;
  std::vector<double> t(best_len), ph(best_len);
  for (int j = 0; j < best_len; ++j) {
    t[j] = centre[best_a + j];
    ph[j] = phase[best_a + j];
    if (j > 0) ph[j] += 2 * kPi * std::round((ph[j - 1] - ph[j]) / (2 * kPi));
  }
  // Windows past the graduation (grains beside the ruler's end) keep some amplitude but not
  // the phase: drop end windows more than 1 rad off the line.
  LineFit lf = fit_line(t, ph);
  int a = 0, e = best_len;
  while (e - a > 4) {
    auto res = [&](int j) {
      double tm = 0, pm = 0;
      for (int i = a; i < e; ++i) tm += t[i], pm += ph[i];
      tm /= e - a;
      pm /= e - a;
      return std::abs(ph[j] - pm - lf.slope * (t[j] - tm));
    };
    const double ra = res(a), re = res(e - 1);
    if (std::max(ra, re) <= 1.0) break;
    if (ra >= re)
      ++a;
    else
      --e;
    lf = fit_line(std::vector<double>(t.begin() + a, t.begin() + e),
                  std::vector<double>(ph.begin() + a, ph.begin() + e));
  }
  best_a += a;
  best_len = e - a;
  r.ok = true;
  r.freq = f + lf.slope / (2 * kPi);
  r.freq_se = lf.slope_se / (2 * kPi);
  r.phase_rms = lf.rms;
  r.t0 = best_a * w;
  r.t1 = (best_a + best_len) * w;
  return r;
}

struct Segment {
  Eigen::Vector2d a, b;
  double length() const { return (b - a).norm(); }
};

// Long straight edges, longest first, near-duplicates (same line within 3 deg, 4 px) dropped.
std::vector<Segment> straight_edges(const cv::Mat& grey8, double min_len) {
  cv::Mat blurred, edges, dummy;
  cv::GaussianBlur(grey8, blurred, cv::Size(0, 0), 1.2);
  const double hi = cv::threshold(blurred, dummy, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::Canny(blurred, edges, std::max(10.0, hi * 0.25), std::max(20.0, hi * 0.5));
  std::vector<cv::Vec4i> lines;
  cv::HoughLinesP(edges, lines, 1, kPi / 360, static_cast<int>(min_len / 2), min_len, 4);
  std::vector<Segment> segs;
  for (const cv::Vec4i& l : lines) segs.push_back({{l[0], l[1]}, {l[2], l[3]}});
  std::sort(segs.begin(), segs.end(),
            [](const Segment& x, const Segment& y) { return x.length() > y.length(); });
  std::vector<Segment> kept;
  for (const Segment& s : segs) {
    const Eigen::Vector2d u = (s.b - s.a).normalized();
    bool dup = false;
    for (const Segment& k : kept) {
      const Eigen::Vector2d v = (k.b - k.a).normalized();
      if (std::abs(u.x() * v.y() - u.y() * v.x()) > std::sin(3 * kPi / 180)) continue;
      const Eigen::Vector2d mid = 0.5 * (s.a + s.b) - k.a;
      const double along = mid.dot(v), across = std::abs(mid.x() * v.y() - mid.y() * v.x());
      if (across < 4 && along > -0.5 * s.length() && along < k.length() + 0.5 * s.length()) {
        dup = true;
        break;
      }
    }
    if (!dup) kept.push_back(s);
    if (kept.size() >= 40) break;
  }
  return kept;
}

struct Candidate {
  bool ok = false;
  double period = 0, period_se = 0, ratio = 0, phase_rms = 0;
  int n_periods = 0;
  Eigen::Vector2d start{0, 0}, end{0, 0};
  Outline strip;
};

// Everything found along one edge; `best_seen` collects the strongest peak for the error text.
std::vector<Candidate> examine_edge(const cv::Mat& grey, const Segment& seg,
                                    const RulerSettings& st, double& best_ratio,
                                    double& best_period) {
  std::vector<Candidate> out;
  const Eigen::Vector2d u = (seg.b - seg.a).normalized();
  const Eigen::Vector2d nrm(-u.y(), u.x());
  // Extend the edge by 15 % each way (occluded ends); the phase fit trims what is not ruler.
  const double ext = 0.15 * seg.length();
  const Eigen::Vector2d p0 = seg.a - ext * u;
  const int len = static_cast<int>(seg.length() + 2 * ext);
  const int depth = std::clamp(len / 4, 24, 250);
  const int rows = 2 * depth;
  cv::Mat mx(rows, len, CV_32F), my(rows, len, CV_32F);
  for (int r = 0; r < rows; ++r)
    for (int t = 0; t < len; ++t) {
      const Eigen::Vector2d q = p0 + t * u + (r - depth) * nrm;
      mx.at<float>(r, t) = static_cast<float>(q.x());
      my.at<float>(r, t) = static_cast<float>(q.y());
    }
  cv::Mat strip;
  cv::remap(grey, strip, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(-1));

  int nfft = 1;
  while (nfft < kPad * len) nfft *= 2;
  PowerSpectrum spectrum(nfft);
  const double f_lo = std::max(1.0 / st.max_period_px, st.min_periods / static_cast<double>(len));
  const int k_lo = static_cast<int>(std::ceil(f_lo * nfft));
  const int k_hi = std::min(nfft / 2 - 2, static_cast<int>(std::floor(nfft / st.min_period_px)));
  if (k_hi <= k_lo + 2) return out;

  const int nb = rows / kBand;
  std::vector<std::vector<double>> profile(nb, std::vector<double>(len, 0));
  std::vector<BandPeak> peak(nb);
  std::vector<bool> valid(nb, true);
  std::vector<double> p;
  for (int b = 0; b < nb; ++b) {
    for (int r = b * kBand; r < (b + 1) * kBand; ++r)
      for (int t = 0; t < len; ++t) {
        const float v = strip.at<float>(r, t);
        if (v < 0) valid[b] = false;
        profile[b][t] += v / kBand;
      }
    if (!valid[b]) continue;  // leaves the photo
    spectrum(detrend_window(profile[b]), p);
    peak[b] = band_peak(p, k_lo, k_hi, nfft);
    if (peak[b].ratio > best_ratio) best_ratio = peak[b].ratio, best_period = 1 / peak[b].freq;
  }

  // Runs of >= 2 adjacent bands above the ratio sharing one period (within 3 %).
  for (int b = 0; b < nb;) {
    auto good = [&](int i) { return valid[i] && peak[i].ratio >= st.min_peak_ratio; };
    if (!good(b)) {
      ++b;
      continue;
    }
    int e = b + 1;
    while (e < nb && good(e) && std::abs(peak[e].freq / peak[b].freq - 1) < 0.03) ++e;
    const int ba = b, bb = e;  // [ba, bb)
    b = e;
    if (bb - ba < 2) continue;
    std::vector<double> avg(len, 0);
    double f_mean = 0;
    for (int i = ba; i < bb; ++i) {
      f_mean += peak[i].freq / (bb - ba);
      for (int t = 0; t < len; ++t) avg[t] += profile[i][t] / (bb - ba);
    }
    spectrum(detrend_window(avg), p);
    const int kc = static_cast<int>(std::lround(f_mean * nfft));
    const int half = std::max(2, static_cast<int>(0.03 * kc));
    const int k = argmax(p, kc - half, kc + half);
    Candidate c;
    c.ratio = peak_ratio(p, k, k_lo, k_hi);
    double f = refine_bin(p, k) / nfft;
    PhaseFit fit = phase_fit(avg, f);
    if (fit.ok) fit = phase_fit(avg, fit.freq);  // second pass at the corrected frequency
    if (!fit.ok || !(fit.freq > 0)) continue;
    // The edge found may be tilted against the ruler's axis by a small angle d: along it the
    // ticks repeat at f cos d, and across it (from band to band) their phase moves by
    // 2 pi f sin d per px. Both components give the tick frequency itself.
    double fs = 0, fs_se = 0;
    if (bb - ba >= 3) {
      std::vector<double> sb, ph;
      for (int i = ba; i < bb; ++i) {
        double mean = 0;
        for (int t = fit.t0; t < fit.t1; ++t) mean += profile[i][t];
        mean /= fit.t1 - fit.t0;
        std::complex<double> z = 0;
        for (int t = fit.t0; t < fit.t1; ++t)
          z += (profile[i][t] - mean) * std::polar(1.0, -2 * kPi * fit.freq * t);
        sb.push_back((i + 0.5) * kBand);
        ph.push_back(std::arg(z));
        if (ph.size() > 1)
          ph.back() += 2 * kPi * std::round((ph[ph.size() - 2] - ph.back()) / (2 * kPi));
      }
      const LineFit lf = fit_line(sb, ph);
      fs = lf.slope / (2 * kPi);
      fs_se = lf.slope_se / (2 * kPi);
    }
    f = std::hypot(fit.freq, fs);
    const double f_se = std::hypot(fit.freq * fit.freq_se, fs * fs_se) / f;
    c.period = 1 / f;
    c.period_se = f_se / (f * f);
    c.phase_rms = fit.phase_rms;
    c.n_periods = static_cast<int>(std::floor((fit.t1 - fit.t0) * f));
    if (c.ratio < st.min_peak_ratio || c.n_periods < st.min_periods ||
        c.phase_rms > st.max_phase_rms)
      continue;
    c.ok = true;
    c.start = p0 + fit.t0 * u;
    c.end = p0 + fit.t1 * u;

    // Widen across the plain ruler surface beside the tick band.
    std::vector<double> band_vals;
    for (int r = ba * kBand; r < bb * kBand; ++r)
      for (int t = fit.t0; t < fit.t1; ++t) band_vals.push_back(strip.at<float>(r, t));
    // The band's grey levels split in two (2-means): ticks and the ruler surface between
    // them, the majority. A row belongs to the ruler while >= 50 % of it stays within 30 %
    // of that contrast of the surface's median level.
    double lo_m = band_vals.front(), hi_m = band_vals.front();
    for (double v : band_vals) lo_m = std::min(lo_m, v), hi_m = std::max(hi_m, v);
    std::vector<double> lower, upper;
    for (int it = 0; it < 10; ++it) {
      const double cut = 0.5 * (lo_m + hi_m);
      lower.clear();
      upper.clear();
      for (double v : band_vals) (v < cut ? lower : upper).push_back(v);
      if (lower.empty() || upper.empty()) break;
      lo_m = 0;
      hi_m = 0;
      for (double v : lower) lo_m += v / static_cast<double>(lower.size());
      for (double v : upper) hi_m += v / static_cast<double>(upper.size());
    }
    const double ref = median_of(upper.size() >= lower.size() ? upper : lower);
    const double tol = std::max(8.0, 0.3 * (hi_m - lo_m));
    auto surface_row = [&](int r) {
      int in = 0, n = 0;
      for (int t = fit.t0; t < fit.t1; ++t, ++n) {
        const float v = strip.at<float>(r, t);
        if (v >= 0 && std::abs(v - ref) <= tol) ++in;
      }
      return n > 0 && in >= 0.5 * n;
    };
    // Gaps as wide as the tick band are crossed (printed numbers, a second row of ticks).
    const int max_misses = std::max(3, (bb - ba) * kBand);
    auto widen = [&](int r, int step) {
      int last = r, misses = 0;
      for (int q = r + step; q >= 0 && q < rows && misses < max_misses; q += step) {
        if (surface_row(q)) {
          last = q;
          misses = 0;
        } else {
          ++misses;
        }
      }
      return last;
    };
    const int r_lo = widen(ba * kBand, -1) - 2, r_hi = widen(bb * kBand - 1, +1) + 2;
    const double s_lo = r_lo - depth, s_hi = r_hi - depth;
    c.strip.resize(4, 2);
    const Eigen::Vector2d corners[4] = {c.start + s_lo * nrm, c.end + s_lo * nrm,
                                        c.end + s_hi * nrm, c.start + s_hi * nrm};
    for (int i = 0; i < 4; ++i) c.strip.row(i) = corners[i].transpose();
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

GreyRegion grey_region(const Image& photo, std::optional<PixelRect> region, const char* who) {
  if (photo.width <= 0 || photo.height <= 0 || (photo.channels != 1 && photo.channels != 3))
    throw std::invalid_argument(std::string(who) + ": empty image or unsupported channel count");
  const int type = photo.channels == 1 ? CV_8UC1 : CV_8UC3;
  cv::Mat src(photo.height, photo.width, type, const_cast<std::uint8_t*>(photo.data.data()));
  GreyRegion g;
  if (photo.channels == 3)
    cv::cvtColor(src, g.grey8, cv::COLOR_BGR2GRAY);
  else
    g.grey8 = src.clone();
  if (region && region->width > 0 && region->height > 0) {
    const cv::Rect r = cv::Rect(region->x, region->y, region->width, region->height) &
                       cv::Rect(0, 0, photo.width, photo.height);
    if (r.area() == 0)
      throw std::invalid_argument(std::string(who) + ": the region lies outside the photo");
    g.grey8 = g.grey8(r).clone();
    g.offset = {r.x, r.y};
  }
  return g;
}

RulerMatch find_ruler(const Image& photo, const RulerSettings& st,
                      std::optional<PixelRect> region) {
  if (st.pattern == RulerPattern::kBlocks) return find_block_bar(photo, st, region);
  validate(st);
  const auto [grey8, offset] = grey_region(photo, region, "find_ruler");
  cv::Mat grey;
  grey8.convertTo(grey, CV_32F);

  const std::vector<Segment> edges = straight_edges(grey8, st.min_edge_length_px);
  std::vector<Candidate> found;
  double best_ratio = 0, best_period = 0;
  for (const Segment& e : edges)
    for (Candidate& c : examine_edge(grey, e, st, best_ratio, best_period))
      found.push_back(std::move(c));
  if (found.empty()) {
    std::ostringstream o;
    o << "no ruler graduation found: " << edges.size()
      << " straight edges of >= " << st.min_edge_length_px << " px tried";
    if (best_ratio > 0)
      o << "; the strongest periodic pattern in a band beside them (period " << best_period
        << " px) has peak ratio " << best_ratio << "; a graduation needs >= " << st.min_peak_ratio
        << " in >= 2 adjacent bands, over >= " << st.min_periods
        << " ticks with phase RMS <= " << st.max_phase_rms << " rad";
    throw std::invalid_argument(o.str());
  }
  // The strongest pattern names the ruler; its graduation is the finest period it is an
  // integer multiple of (a strip beside the long ticks only shows a multiple of the tick
  // spacing); of the strips with that period (several edges of the same ruler), the one
  // with the smallest relative standard error.
  const auto strongest =
      std::max_element(found.begin(), found.end(),
                       [](const Candidate& a, const Candidate& b) { return a.ratio < b.ratio; });
  double finest = strongest->period;
  for (const Candidate& c : found) {
    const double m = strongest->period / c.period;
    if (m > 0.98 && m < 10.5 && std::abs(m - std::round(m)) < 0.02 * m)
      finest = std::min(finest, c.period);
  }
  const Candidate* pick = nullptr;
  for (const Candidate& c : found)
    if (std::abs(c.period / finest - 1) < 0.02 &&
        (!pick || c.period_se / c.period < pick->period_se / pick->period))
      pick = &c;

  RulerMatch m;
  m.period_px = pick->period;
  // 2 sigma, at least a twentieth of a period over the stretch (1/(20 n) relative).
  const double stretch = (pick->end - pick->start).norm();
  const double floor_px = pick->period * pick->period / 20.0 / stretch;
  m.period_uncertainty_px = std::max(2 * pick->period_se, floor_px);
  m.mm_per_px = st.graduation_mm / m.period_px;
  m.mm_per_px_uncertainty = m.mm_per_px * m.period_uncertainty_px / m.period_px;
  m.n_periods = pick->n_periods;
  m.peak_ratio = pick->ratio;
  m.phase_rms = pick->phase_rms;
  m.start_px = pick->start + offset;
  m.end_px = pick->end + offset;
  m.strip_px = pick->strip;
  m.strip_px.rowwise() += offset.transpose();
  // Further stretches past an end of the picked one along its axis (the next leg past a
  // joint, or another ruler beyond it): a stretch beside it is the same leg seen from its other
  // edge, whose strip would reach over the grains beside the ruler.
  const Eigen::Vector2d axis = (pick->end - pick->start).normalized();
  for (const Candidate& c : found) {
    if (&c == pick || std::abs(c.period / pick->period - 1) >= 0.02) continue;
    const double a0 = axis.dot(c.start - pick->start), a1 = axis.dot(c.end - pick->start);
    if (std::max(a0, a1) > 0 && std::min(a0, a1) < stretch) continue;
    const Eigen::Vector2d mid = 0.5 * (c.start + c.end);
    bool elsewhere = !inside_convex_polygon(pick->strip, mid);
    for (const Outline& o : m.more_strips_px)
      elsewhere = elsewhere && !inside_convex_polygon(o, mid + offset);
    if (!elsewhere) continue;
    Outline o = c.strip;
    o.rowwise() += offset.transpose();
    m.more_strips_px.push_back(std::move(o));
  }
  m.n_edges_tried = static_cast<int>(edges.size());
  return m;
}

}  // namespace shape

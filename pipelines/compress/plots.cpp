#include "pipelines/compress/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "pipelines/common/output.hpp"

namespace pipelines {
namespace {

const cv::Scalar kBlack(0, 0, 0), kGrey(150, 150, 150), kLight(215, 215, 215), kRed(30, 30, 220),
    kBlue(200, 110, 40), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar bgr(const std::array<int, 3>& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

void text(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.5,
          const cv::Scalar& c = kBlack, int align = 0, int thick = 1) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, thick, &base);
  if (align == 1) p.x -= sz.width / 2;
  if (align == 2) p.x -= sz.width;
  cv::putText(img, s, p, kFont, scale, c, thick, cv::LINE_AA);
}

/// Text rotated by 90 degrees (for y axis labels).
void vertical_text(cv::Mat& img, const std::string& s, cv::Point centre, double scale = 0.5) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
  cv::Mat t(sz.height + base + 4, sz.width + 4, CV_8UC3, kWhite);
  cv::putText(t, s, {2, sz.height + 1}, kFont, scale, kBlack, 1, cv::LINE_AA);
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect roi(centre.x - r.cols / 2, centre.y - r.rows / 2, r.cols, r.rows);
  if ((roi & cv::Rect(0, 0, img.cols, img.rows)) == roi) r.copyTo(img(roi));
}

std::vector<double> nice_ticks(double lo, double hi, int want = 6) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / want, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step)
    t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  return t;
}

std::string tick_label(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// A plotting frame: data ranges mapped into a pixel box, with ticks and labels.
struct Axes {
  cv::Rect box;
  double x0, x1, y0, y1;
  cv::Point map(double x, double y) const {
    return {box.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * box.width)),
            box.y + box.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * box.height))};
  }
  void draw(cv::Mat& img, const std::string& title, const std::string& xl,
            const std::string& yl) const {
    for (double t : nice_ticks(x0, x1)) {
      const cv::Point p = map(t, y0);
      cv::line(img, {p.x, box.y}, {p.x, box.y + box.height}, kLight, 1);
      cv::line(img, p, {p.x, p.y + 5}, kBlack, 1);
      text(img, tick_label(t), {p.x, p.y + 20}, 0.42, kBlack, 1);
    }
    for (double t : nice_ticks(y0, y1)) {
      const cv::Point p = map(x0, t);
      cv::line(img, {box.x, p.y}, {box.x + box.width, p.y}, kLight, 1);
      cv::line(img, {p.x - 5, p.y}, p, kBlack, 1);
      text(img, tick_label(t), {p.x - 8, p.y + 5}, 0.42, kBlack, 2);
    }
    cv::rectangle(img, box, kBlack, 1);
    text(img, title, {box.x + box.width / 2, box.y - 12}, 0.55, kBlack, 1, 1);
    text(img, xl, {box.x + box.width / 2, box.y + box.height + 42}, 0.5, kBlack, 1);
    vertical_text(img, yl, {box.x - 55, box.y + box.height / 2});
  }
};

void save_png(const cv::Mat& img, const std::filesystem::path& file) {
  std::vector<uchar> buf;
  try {
    if (!cv::imencode(".png", img, buf)) throw std::runtime_error("encoder refused the image");
  } catch (const cv::Exception& e) {
    throw std::runtime_error(file.string() + ": PNG encoding failed: " + e.what());
  }
  write_file_atomic(file, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

cv::Scalar viridis(double t) {
  static cv::Mat lut;
  if (lut.empty()) {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int k = 0; k < 256; ++k) ramp.at<uchar>(0, k) = static_cast<uchar>(k);
    cv::applyColorMap(ramp, lut, cv::COLORMAP_VIRIDIS);
  }
  const int k = std::clamp(static_cast<int>(t * 255), 0, 255);
  const cv::Vec3b c = lut.at<cv::Vec3b>(0, k);
  return cv::Scalar(c[0], c[1], c[2]);
}

std::string safe_name(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '_';
  return o;
}

/// Vertical section (x-z plane) of the force-chain network of one state.
void force_chain_plot(const CompressionRun& run, const StateSnapshot& s, const std::string& name,
                      double strong_fraction, double slab, const std::filesystem::path& file) {
  const double R = run.drum_radius, H = run.initial_height * 1.05;
  const int w_px = 560;
  const double ppm = (w_px - 140) / (2 * R);
  const int h_px = static_cast<int>(H * ppm) + 150;
  cv::Mat img(h_px, w_px, CV_8UC3, kWhite);
  auto map = [&](double x, double z) {
    return cv::Point(70 + static_cast<int>(std::lround((x + R) * ppm)),
                     h_px - 70 - static_cast<int>(std::lround(z * ppm)));
  };
  // Drum, floor, platen.
  cv::line(img, map(-R, 0), map(-R, H), kBlack, 2);
  cv::line(img, map(R, 0), map(R, H), kBlack, 2);
  cv::line(img, map(-R, 0), map(R, 0), kBlack, 2);
  cv::line(img, map(-R, s.platen_z), map(R, s.platen_z), kBlack, 3);
  // Sphere sections in the slab.
  for (std::size_t k = 0; k < s.sphere_pos.size(); ++k) {
    const dem::Vec3 p = s.sphere_pos[k];
    const double r = run.sphere_radius[k];
    if (std::abs(p.y) > 0.5 * slab + r) continue;
    const double rr = std::abs(p.y) < r ? std::sqrt(r * r - p.y * p.y) : 0.3 * r;
    cv::circle(img, map(p.x, p.z), std::max(1, static_cast<int>(rr * ppm)), kLight, 1, cv::LINE_AA);
  }
  double fmax = 0;
  for (const dem::ContactRecord& c : s.contacts)
    if (c.wall < 0 && c.normal_force > 0) fmax = std::max(fmax, dem::norm(c.force));
  long n_strong = 0, n_weak = 0;
  for (int pass = 0; pass < 2; ++pass)  // weak first, strong on top
    for (const dem::ContactRecord& c : s.contacts) {
      if (!(c.normal_force > 0) || std::abs(c.point.y) > 0.5 * slab || !(fmax > 0)) continue;
      const double f = dem::norm(c.force);
      const bool strong = f > strong_fraction * fmax;
      if (strong != (pass == 1)) continue;
      const dem::Vec3 a = s.body_pos[c.body_i];
      const dem::Vec3 b = c.body_j >= 0 ? s.body_pos[c.body_j] : c.point;
      const int width = 1 + static_cast<int>(std::lround(7.0 * std::min(1.0, f / fmax)));
      cv::line(img, map(a.x, a.z), map(b.x, b.z), strong ? kRed : kBlue, width, cv::LINE_AA);
      if (c.wall < 0) (strong ? n_strong : n_weak) += 1;
    }
  char buf[200];
  std::snprintf(buf, sizeof buf, "Force chains, state %s: %.2f MPa, strain %.3f", name.c_str(),
                s.stress * 1e-6, s.strain);
  text(img, buf, {w_px / 2, 28}, 0.55, kBlack, 1);
  std::snprintf(buf, sizeof buf,
                "section |y| < %.0f mm: %ld strong (red, F > %.2f Fmax), %ld weak (blue)",
                0.5 * slab * 1e3, n_strong, strong_fraction, n_weak);
  text(img, buf, {w_px / 2, 50}, 0.42, kBlack, 1);
  std::snprintf(buf, sizeof buf, "line width ~ force; Fmax = %.0f N; x [mm] from -%.0f to %.0f",
                fmax, R * 1e3, R * 1e3);
  text(img, buf, {w_px / 2, h_px - 40}, 0.42, kBlack, 1);
  for (double z = 0; z <= H + 1e-9; z += 0.02) {
    const cv::Point p = map(-R, z);
    cv::line(img, {p.x - 6, p.y}, p, kBlack, 1);
    text(img, tick_label(std::round(z * 1e3)), {p.x - 9, p.y + 5}, 0.4, kBlack, 2);
  }
  vertical_text(img, "height z [mm]", {18, h_px / 2});
  save_png(img, file);
}

/// Trajectories of the particles of the section and angular speeds by height.
void trajectory_plot(const CompressionRun& run, const std::vector<const StateSnapshot*>& st,
                     double slab, const std::filesystem::path& file) {
  const StateSnapshot& a = *st.front();
  const StateSnapshot& b = *st.back();
  const double R = run.drum_radius, H = run.initial_height * 1.05;
  const int panel_w = 460;
  const double ppm = (panel_w - 60) / (2 * R);
  const int plot_h = static_cast<int>(H * ppm);
  const int w_px = panel_w + 2 * 330 + 40, h_px = plot_h + 170;
  cv::Mat img(h_px, w_px, CV_8UC3, kWhite);
  auto map = [&](double x, double z) {
    return cv::Point(70 + static_cast<int>(std::lround((x + R) * ppm)),
                     100 + plot_h - static_cast<int>(std::lround(z * ppm)));
  };
  cv::line(img, map(-R, 0), map(-R, H), kBlack, 2);
  cv::line(img, map(R, 0), map(R, H), kBlack, 2);
  cv::line(img, map(-R, 0), map(R, 0), kBlack, 2);
  const double dt = b.time - a.time;
  std::vector<double> height, disp, omega;
  double omax = 0, dmax = 0;
  for (std::size_t k = 0; k < a.body_pos.size(); ++k) {
    height.push_back(a.body_pos[k].z);
    disp.push_back(dem::norm(b.body_pos[k] - a.body_pos[k]));
    omega.push_back(dt > 0 ? rotation_angle(a.body_quat[k], b.body_quat[k]) / dt : 0.0);
    omax = std::max(omax, omega.back());
    dmax = std::max(dmax, disp.back());
  }
  // Magnify the paths so millimetre motions are visible.
  const double mag = dmax > 0 ? std::clamp(0.08 * R / dmax, 1.0, 20.0) : 1.0;
  for (std::size_t k = 0; k < a.body_pos.size(); ++k) {
    if (std::abs(a.body_pos[k].y) > 0.5 * slab) continue;
    const cv::Scalar col = viridis(omax > 0 ? omega[k] / omax : 0.0);
    const dem::Vec3 p0 = a.body_pos[k];
    cv::circle(img, map(p0.x, p0.z), 2, kGrey, -1, cv::LINE_AA);
    for (std::size_t s = 1; s < st.size(); ++s) {
      const dem::Vec3 q0 = p0 + mag * (st[s - 1]->body_pos[k] - p0);
      const dem::Vec3 q1 = p0 + mag * (st[s]->body_pos[k] - p0);
      cv::line(img, map(q0.x, q0.z), map(q1.x, q1.z), col, 2, cv::LINE_AA);
    }
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "Trajectories %s -> %s (section |y| < %.0f mm, x%.1f)",
                a.label.c_str(), b.label.c_str(), 0.5 * slab * 1e3, mag);
  text(img, buf, {70 + panel_w / 2 - 30, 40}, 0.5, kBlack, 1);
  text(img, "colour: mean angular speed (viridis, 0 to max)", {70 + panel_w / 2 - 30, 62}, 0.42,
       kBlack, 1);
  for (int k = 0; k < 100; ++k)
    cv::line(img, {100 + 3 * k, h_px - 40}, {100 + 3 * k, h_px - 28}, viridis(k / 99.0), 3);
  text(img, "0", {100, h_px - 12}, 0.4, kBlack, 1);
  std::snprintf(buf, sizeof buf, "%.2f rad/s", omax);
  text(img, buf, {400, h_px - 12}, 0.4, kBlack, 1);
  // Displacement and angular speed against the starting height.
  auto scatter = [&](int x0, const std::vector<double>& v, double scale, const std::string& title,
                     const std::string& xl) {
    double vmax = 0;
    for (double x : v) vmax = std::max(vmax, x * scale);
    Axes ax{cv::Rect(x0 + 70, 100, 230, plot_h), 0, vmax > 0 ? vmax * 1.05 : 1, 0, H * 1e3};
    ax.draw(img, title, xl, "initial height [mm]");
    for (std::size_t k = 0; k < v.size(); ++k)
      cv::circle(img, ax.map(v[k] * scale, height[k] * 1e3), 2, kBlue, -1, cv::LINE_AA);
  };
  scatter(panel_w + 20, disp, 1e3, "Displacement", "|displacement| [mm]");
  scatter(panel_w + 350, omega, 1.0, "Angular speed", "rotation / time [rad/s]");
  save_png(img, file);
}

}  // namespace

void write_line_plot(const std::filesystem::path& file, const std::string& title,
                     const std::string& x_label, const std::string& y_label,
                     const std::vector<PlotSeries>& series) {
  double x0 = 1e300, x1 = -1e300, y0 = 0, y1 = -1e300;
  for (const PlotSeries& s : series)
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      x0 = std::min(x0, s.x[k]);
      x1 = std::max(x1, s.x[k]);
      y0 = std::min(y0, s.y[k]);
      y1 = std::max(y1, s.y[k]);
    }
  if (!(x1 > x0)) x1 = x0 + 1, x0 -= (x0 > 0 ? 0 : 0);
  if (!(y1 > y0)) y1 = y0 + 1;
  const double px = 0.04 * (x1 - x0);
  cv::Mat img(560, 800, CV_8UC3, kWhite);
  Axes ax{cv::Rect(95, 55, 560, 420), x0 - px, x1 + px, y0, y1 * 1.05};
  ax.draw(img, title, x_label, y_label);
  int ly = 70;
  for (const PlotSeries& s : series) {
    std::vector<cv::Point> pts;
    for (std::size_t k = 0; k < s.x.size(); ++k)
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) pts.push_back(ax.map(s.x[k], s.y[k]));
    if (pts.size() > 1) cv::polylines(img, pts, false, bgr(s.rgb), 2, cv::LINE_AA);
    if (s.markers)
      for (const cv::Point& p : pts) cv::circle(img, p, 4, bgr(s.rgb), -1, cv::LINE_AA);
    cv::line(img, {670, ly - 4}, {695, ly - 4}, bgr(s.rgb), 3);
    text(img, s.name, {700, ly}, 0.42);
    ly += 22;
  }
  save_png(img, file);
}

std::vector<std::string> write_compression_plots(const CompressionRun& run,
                                                 const MacroAnalysis& macro,
                                                 const std::vector<std::size_t>& idx,
                                                 const std::vector<std::string>& names,
                                                 double strong_fraction, double slab,
                                                 const std::filesystem::path& out) {
  std::vector<std::string> files;
  // Stress-strain curve with the typical points.
  {
    cv::Mat img(600, 860, CV_8UC3, kWhite);
    double e1 = 0, s1 = 0;
    for (const CurvePoint& p : run.curve) {
      e1 = std::max(e1, p.strain);
      s1 = std::max(s1, p.stress * 1e-6);
    }
    Axes ax{cv::Rect(95, 55, 620, 460), 0, std::max(e1 * 1.05, 1e-3), 0, std::max(s1 * 1.08, 1e-3)};
    ax.draw(img, "Confined compression: platen stress vs strain", "strain [-]", "stress [MPa]");
    std::vector<cv::Point> pts;
    for (const CurvePoint& p : run.curve)
      pts.push_back(ax.map(p.strain, std::max(0.0, p.stress * 1e-6)));
    cv::polylines(img, pts, false, kBlue, 2, cv::LINE_AA);
    for (const TypicalPoint& t : macro.typical) {
      const cv::Point p = ax.map(t.strain, t.stress * 1e-6);
      cv::circle(img, p, 6, kRed, -1, cv::LINE_AA);
      char b[64];
      std::snprintf(b, sizeof b, "%s (%.3f, %.2f MPa)", t.name.c_str(), t.strain, t.stress * 1e-6);
      text(img, b, {p.x - 12, p.y - 12}, 0.45, kRed, 2);
    }
    int ly = 75;
    cv::line(img, {730, ly - 4}, {755, ly - 4}, kBlue, 3);
    text(img, "simulation", {760, ly}, 0.42);
    ly += 22;
    cv::circle(img, {742, ly - 4}, 5, kRed, -1);
    text(img, "typical points", {760, ly}, 0.42);
    ly += 30;
    for (const ModulusInterval& m : macro.moduli) {
      char b[80];
      std::snprintf(b, sizeof b, "Es %.1f-%.1f: %.0f MPa", m.stress_lo * 1e-6, m.stress_hi * 1e-6,
                    m.modulus * 1e-6);
      text(img, b, {722, ly}, 0.36);
      ly += 18;
    }
    save_png(img, out / "stress_strain.png");
    files.push_back("stress_strain.png");
  }
  std::vector<const StateSnapshot*> st;
  std::vector<std::size_t> seen;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::string f = "force_chains_" + safe_name(names[k]) + ".png";
    force_chain_plot(run, run.snapshots[idx[k]], names[k], strong_fraction, slab, out / f);
    files.push_back(f);
    if (std::find(seen.begin(), seen.end(), idx[k]) == seen.end()) {
      seen.push_back(idx[k]);
      st.push_back(&run.snapshots[idx[k]]);
    }
  }
  if (st.size() >= 2) {
    trajectory_plot(run, st, slab, out / "trajectories.png");
    files.push_back("trajectories.png");
  }
  return files;
}

}  // namespace pipelines

#include "pipelines/compress/plots.hpp"

#include <plplot/plstream.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <system_error>

#include "core/file_names.hpp"
#include "pipelines/common/output.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

// cmap0 slots set by every figure.
enum Colour : int {
  kWhite = 0,
  kBlack = 1,
  kGrey = 2,
  kLight = 3,
  kRed = 4,
  kBlue = 5,
  kOrange = 6,
  kGreen = 7,
  kFree = 8,  // set per series
};

/// Draws one figure with `draw` into `png` (PLplot's cairo PNG driver) and the same figure
/// into the .svg beside it (cairo SVG: vector, for papers). Each is written under a temporary
/// name and renamed into place, so a reader never sees half a file.
/// \throws std::runtime_error naming the file when PLplot wrote nothing.
void render(const fs::path& png, int width_px, int height_px,
            const std::function<void(plstream&)>& draw) {
  for (const char* device : {"pngcairo", "svgcairo"}) {
    const bool is_png = std::string(device) == "pngcairo";
    fs::path target = png;
    if (!is_png) target.replace_extension(".svg");
    fs::path tmp = target;
    tmp += ".part";
    tmp += std::to_string(::getpid());
    {
      plstream pls;
      pls.sdev(device);
      pls.sfnam(tmp.c_str());
      pls.spage(0, 0, width_px, height_px, 0, 0);
      pls.scol0(kWhite, 255, 255, 255);
      pls.scol0(kBlack, 0, 0, 0);
      pls.scol0(kGrey, 140, 140, 140);
      pls.scol0(kLight, 220, 220, 220);
      pls.scol0(kRed, 215, 40, 40);
      pls.scol0(kBlue, 35, 100, 190);
      pls.scol0(kOrange, 235, 140, 20);
      pls.scol0(kGreen, 30, 150, 60);
      pls.init();
      pls.adv(0);
      pls.col0(kBlack);
      draw(pls);
    }  // the destructor ends the stream and writes the file
    std::error_code ec;
    if (!fs::exists(tmp, ec) || fs::file_size(tmp, ec) == 0)
      throw std::runtime_error(target.string() + ": PLplot (" + device + ") wrote no file");
    fs::rename(tmp, target, ec);
    if (ec) throw std::runtime_error(target.string() + ": cannot write the plot: " + ec.message());
  }
}

/// A marker glyph centred at world (x, y) (a glyph keeps its shape where the world's x and y
/// scales differ, as on a stress-strain plot).
void marker(plstream& pls, double x, double y, const char* glyph = "●") {
  PLFLT px = x, py = y;
  pls.string(1, &px, &py, glyph);
}

void polyline(plstream& pls, const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() >= 2) pls.line(static_cast<PLINT>(x.size()), x.data(), y.data());
}

void segment(plstream& pls, double x0, double y0, double x1, double y1) {
  PLFLT x[2] = {x0, x1}, y[2] = {y0, y1};
  pls.line(2, x, y);
}

/// Axes with grid, ticks, tick labels and the three labels, in the current window.
void frame(plstream& pls, const char* x_label, const char* y_label, const char* title,
           bool grid = true) {
  if (grid) {
    pls.col0(kLight);
    pls.width(0.5);
    pls.box("g", 0, 0, "g", 0, 0);
  }
  pls.col0(kBlack);
  pls.width(1.0);
  pls.sxax(6, 0);  // plain decimals (0.005), not a x10^-3 factor at the axis end
  pls.syax(6, 0);
  pls.box("bcnst", 0, 0, "bcnstv", 0, 0);
  pls.lab(x_label, y_label, title);
}

/// A labelled scale bar of `length` world units (mm) from (x, y), with end ticks.
void scale_bar(plstream& pls, double x, double y, double length, double tick) {
  pls.col0(kBlack);
  pls.width(2.5);
  segment(pls, x, y, x + length, y);
  segment(pls, x, y - tick, x, y + tick);
  segment(pls, x + length, y - tick, x + length, y + tick);
  pls.width(1.0);
  char b[32];
  std::snprintf(b, sizeof b, "%g mm", length);
  pls.ptex(x + length + 0.4 * length, y, 1, 0, 0, b);
}

/// A round length for a scale bar about a fifth of `span` [mm].
double nice_length(double span) {
  const double raw = span / 5, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * mag <= raw) return m * mag;
  return mag;
}

/// Viridis (matplotlib's default map) through five of its control points, as cmap1.
void viridis(plstream& pls) {
  const PLFLT pos[5] = {0, 0.25, 0.5, 0.75, 1};
  const PLFLT r[5] = {68 / 255.0, 59 / 255.0, 33 / 255.0, 94 / 255.0, 253 / 255.0};
  const PLFLT g[5] = {1 / 255.0, 82 / 255.0, 145 / 255.0, 201 / 255.0, 231 / 255.0};
  const PLFLT b[5] = {84 / 255.0, 139 / 255.0, 140 / 255.0, 98 / 255.0, 37 / 255.0};
  pls.scmap1n(256);
  pls.scmap1l(true, 5, pos, r, g, b, nullptr);
}

/// A horizontal colour bar in viewport [x0, x1] x [y0, y1] (normalised page units) from 0 to
/// `max`, with ticks and its label.
void colour_bar(plstream& pls, double x0, double x1, double y0, double y1, double max,
                const char* label) {
  pls.vpor(x0, x1, y0, y1);
  const double top = max > 0 ? max : 1;
  pls.wind(0, top, 0, 1);
  const int n = 64;
  for (int k = 0; k < n; ++k) {
    const double x0k = top * k / n,
                 x1k = top * std::min(k + 1.6, double(n)) / n;  // overlap: no seams
    PLFLT x[4] = {x0k, x1k, x1k, x0k};
    PLFLT y[4] = {0, 0, 1, 1};
    pls.col1((k + 0.5) / n);
    pls.fill(4, x, y);
  }
  pls.col0(kBlack);
  pls.box("bc", 0, 0, "bc", 0, 0);
  pls.box("bnsti", 0, 0, "", 0, 0);  // ticks outward, off the colours
  pls.mtex("b", 3.2, 0.5, 0.5, label);
}

/// Lines of text at the top right of the page, one under the other, from y (page fraction).
void side_text(plstream& pls, double x0, double y, const std::vector<std::string>& lines,
               double step = 0.035) {
  pls.vpor(0, 1, 0, 1);
  pls.wind(0, 1, 0, 1);
  for (const std::string& l : lines) {
    pls.ptex(x0, y, 1, 0, 0, l.c_str());
    y -= step;
  }
}

/// The drum's section in mm: walls at x = +-R, floor at z = 0.
void drum_outline(plstream& pls, double R_mm, double H_mm) {
  pls.col0(kBlack);
  pls.width(2.0);
  segment(pls, -R_mm, 0, -R_mm, H_mm);
  segment(pls, R_mm, 0, R_mm, H_mm);
  segment(pls, -R_mm, 0, R_mm, 0);
  pls.width(1.0);
}

/// Vertical section (x-z plane) of the force-chain network of one state.
void force_chain_plot(const CompressionRun& run, const StateSnapshot& s, const std::string& name,
                      double strong_fraction, double slab, const fs::path& file) {
  const double R = run.drum_radius * 1e3,
               H = std::max(run.initial_height, run.bed.top_max) * 1.05e3;  // [mm]
  const double bottom = -0.14 * H;                                          // room for the bar
  double fmax = 0;
  for (const dem::ContactRecord& c : s.contacts)
    if (c.wall < 0 && c.normal_force > 0) fmax = std::max(fmax, dem::norm(c.force));
  const int w_px = 720;
  const int h_px =
      std::clamp(static_cast<int>(w_px * 0.62 * (H - bottom) / (2 * R)) + 230, 520, 1400);
  render(file, w_px, h_px, [&](plstream& pls) {
    pls.schr(0, 0.75);
    pls.vpas(0.12, 0.95, 0.16, 0.86, (H - bottom) / (2.2 * R));
    pls.wind(-1.1 * R, 1.1 * R, bottom, H);
    char title[200];
    std::snprintf(title, sizeof title, "Force chains, state %s: %.2f MPa, strain %.3f",
                  name.c_str(), s.stress * 1e-6, s.strain);
    frame(pls, "x [mm]", "height z [mm]", "", false);
    pls.mtex("t", 3.6, 0.5, 0.5, title);
    drum_outline(pls, R, H);
    pls.width(3.0);
    const double rp = run.platen_radius > 0 ? run.platen_radius * 1e3 : R;
    segment(pls, -rp, s.platen_z * 1e3, rp, s.platen_z * 1e3);  // the platen
    pls.width(1.0);
    // Sphere sections in the slab (light grey circles).
    pls.col0(kLight);
    for (std::size_t k = 0; k < s.sphere_pos.size(); ++k) {
      const dem::Vec3 p = s.sphere_pos[k];
      const double r = run.sphere_radius[k];
      if (std::abs(p.y) > 0.5 * slab + r) continue;
      const double rr = std::abs(p.y) < r ? std::sqrt(r * r - p.y * p.y) : 0.3 * r;
      pls.arc(p.x * 1e3, p.z * 1e3, rr * 1e3, rr * 1e3, 0, 360, 0, false);
    }
    long n_strong = 0, n_weak = 0;
    for (int pass = 0; pass < 2; ++pass)  // weak first, strong on top
      for (const dem::ContactRecord& c : s.contacts) {
        if (!(c.normal_force > 0) || std::abs(c.point.y) > 0.5 * slab || !(fmax > 0)) continue;
        const double f = dem::norm(c.force);
        const bool strong = f > strong_fraction * fmax;
        if (strong != (pass == 1)) continue;
        const dem::Vec3 a = s.body_pos[c.body_i];
        const dem::Vec3 b = c.body_j >= 0 ? s.body_pos[c.body_j] : c.point;
        pls.col0(strong ? kRed : kBlue);
        pls.width(0.6 + 4.0 * std::min(1.0, f / fmax));
        segment(pls, a.x * 1e3, a.z * 1e3, b.x * 1e3, b.z * 1e3);
        if (c.wall < 0) (strong ? n_strong : n_weak) += 1;
      }
    pls.width(1.0);
    const double bar = nice_length(2 * R);
    scale_bar(pls, -R, 0.55 * bottom, bar, 0.06 * std::abs(bottom));
    char sub[240];
    std::snprintf(sub, sizeof sub,
                  "section |y| < %.0f mm: %ld strong chains (red, F > %.2f Fmax), %ld weak "
                  "(blue)",
                  0.5 * slab * 1e3, n_strong, strong_fraction, n_weak);
    pls.col0(kBlack);
    pls.schr(0, 0.62);
    pls.mtex("t", 2.4, 0.5, 0.5, sub);
    std::snprintf(sub, sizeof sub, "line width ~ contact force; Fmax = %.0f N", fmax);
    pls.mtex("t", 1.0, 0.5, 0.5, sub);
  });
}

/// The study's Fig. 7: the sampled paths of the tracked particles (run.trajectory) in the
/// vertical section, magnified about their starting points, with the thirds of H0 and their
/// motion range; beside it displacement and angular speed of every particle against height
/// between the first and the last analysis state.
void trajectory_plot(const CompressionRun& run, const std::vector<const StateSnapshot*>& st,
                     double slab, const fs::path& file) {
  const StateSnapshot& a = *st.front();
  const StateSnapshot& b = *st.back();
  const double R = run.drum_radius * 1e3,
               H = std::max(run.initial_height, run.bed.top_max) * 1.05e3;  // [mm]
  const double bottom = -0.14 * H;
  const double dt = b.time - a.time;
  std::vector<double> height, disp, omega;
  for (std::size_t k = 0; k < a.body_pos.size(); ++k) {
    height.push_back(a.body_pos[k].z * 1e3);
    disp.push_back(dem::norm(b.body_pos[k] - a.body_pos[k]) * 1e3);
    omega.push_back(dt > 0 ? rotation_angle(a.body_quat[k], b.body_quat[k]) / dt : 0.0);
  }
  // The tracked paths, per particle in sample order [mm], and their mean |omega| [rad/s].
  std::vector<std::vector<dem::Vec3>> path(run.tracked.size());
  std::vector<double> path_omega(run.tracked.size(), 0.0);
  for (std::size_t k = 0; k < run.trajectory.size(); ++k) {
    const std::size_t p = k % std::max<std::size_t>(1, run.tracked.size());
    path[p].push_back(1e3 * run.trajectory[k].position);
    path_omega[p] += dem::norm(run.trajectory[k].angular_velocity);
  }
  double omax = 0, dmax = 0;
  for (std::size_t p = 0; p < path.size(); ++p) {
    if (path[p].empty()) continue;
    path_omega[p] /= path[p].size();
    omax = std::max(omax, path_omega[p]);
    for (const dem::Vec3& q : path[p]) dmax = std::max(dmax, dem::norm(q - path[p].front()));
  }
  const TrackedMotion tm = tracked_motion(run.trajectory, run.initial_height);
  // Magnify the paths so millimetre motions are visible.
  const double mag = dmax > 0 ? std::clamp(0.15 * R / dmax, 1.0, 20.0) : 1.0;
  render(file, 1280, 620, [&](plstream& pls) {
    viridis(pls);
    pls.schr(0, 0.7);
    // Panel 1: the section with the magnified paths.
    pls.vpas(0.05, 0.40, 0.24, 0.88, (H - bottom) / (2.2 * R));
    pls.wind(-1.1 * R, 1.1 * R, bottom, H);
    char title[200];
    if (run.tracked.empty())
      std::snprintf(title, sizeof title, "No tracked particles (analysis.trajectory_particles)");
    else
      std::snprintf(title, sizeof title, "Paths of %zu particles, |y| < %.0f mm, ×%.1f",
                    run.tracked.size(), 0.5 * slab * 1e3, mag);
    frame(pls, "x [mm]", "height z [mm]", "", false);
    pls.mtex("t", 3.6, 0.5, 0.5, title);
    drum_outline(pls, R, H);
    // Thirds of H0 (dashed) and the largest displacement of a tracked particle in each.
    const double h0 = run.initial_height * 1e3;
    pls.col0(kGrey);
    pls.lsty(2);
    for (int t = 1; t < 3; ++t) segment(pls, -R, t * h0 / 3, R, t * h0 / 3);
    pls.lsty(1);
    if (!run.tracked.empty()) {
      char sub[2][120];
      std::snprintf(sub[0], sizeof sub[0], "sampled every %ld steps; largest displacement",
                    run.trajectory_interval);
      std::snprintf(sub[1], sizeof sub[1], "lower | middle | upper third: %.2f | %.2f | %.2f mm",
                    tm.max_displacement[0] * 1e3, tm.max_displacement[1] * 1e3,
                    tm.max_displacement[2] * 1e3);
      pls.col0(kBlack);
      pls.schr(0, 0.55);
      pls.mtex("t", 2.6, 0.5, 0.5, sub[0]);
      pls.mtex("t", 1.1, 0.5, 0.5, sub[1]);
    }
    pls.schr(0, 0.7);
    for (std::size_t p = 0; p < path.size(); ++p) {
      if (path[p].empty()) continue;
      const dem::Vec3 p0 = path[p].front();
      pls.col0(kGrey);
      marker(pls, p0.x, p0.z, "•");
      pls.col1(omax > 0 ? path_omega[p] / omax : 0.0);
      pls.width(2.0);
      std::vector<double> x, z;
      for (const dem::Vec3& q : path[p]) {
        x.push_back(p0.x + mag * (q.x - p0.x));
        z.push_back(p0.z + mag * (q.z - p0.z));
      }
      polyline(pls, x, z);
      pls.width(1.0);
    }
    scale_bar(pls, -R, 0.55 * bottom, nice_length(2 * R), 0.06 * std::abs(bottom));
    colour_bar(pls, 0.08, 0.37, 0.085, 0.115, omax, "mean |#gw| along the path [rad/s]");
    // Panels 2 and 3: displacement and angular speed against the starting height.
    auto scatter = [&](double x0, double x1, const std::vector<double>& v, const char* t,
                       const char* xl) {
      double vmax = 0;
      for (double x : v) vmax = std::max(vmax, x);
      pls.vpor(x0, x1, 0.24, 0.88);
      pls.wind(0, vmax > 0 ? vmax * 1.05 : 1, 0, H);
      frame(pls, xl, "initial height z [mm]", t);
      pls.col0(kBlue);
      for (std::size_t k = 0; k < v.size(); ++k) marker(pls, v[k], height[k], "•");
    };
    std::string t2 = "Displacement, " + a.label + " → " + b.label;
    scatter(0.50, 0.71, disp, t2.c_str(), "|displacement| [mm]");
    scatter(0.79, 0.98, omega, "Angular speed", "rotation / time [rad/s]");
  });
}

}  // namespace

void write_line_plot(const fs::path& file, const std::string& title, const std::string& x_label,
                     const std::string& y_label, const std::vector<PlotSeries>& series) {
  double x0 = 1e300, x1 = -1e300, y0 = 0, y1 = -1e300;
  for (const PlotSeries& s : series)
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      x0 = std::min(x0, s.x[k]);
      x1 = std::max(x1, s.x[k]);
      y0 = std::min(y0, s.y[k]);
      y1 = std::max(y1, s.y[k]);
    }
  if (!(x1 >= x0)) x0 = 0, x1 = 1;
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  const double px = 0.04 * (x1 - x0);
  // y from 0 for data >= 0 (stress, strain); below 0 (e.g. a log10 objective) both ends get
  // a margin, so no marker sits on the frame.
  const double py = 0.05 * (y1 - y0);
  const double y_lo = y0 < 0 ? y0 - py : y0;
  render(file, 1000, 560, [&](plstream& pls) {
    pls.schr(0, 0.8);
    pls.vpor(0.09, 0.68, 0.12, 0.90);
    pls.wind(x0 - px, x1 + px, y_lo, y1 + py);
    frame(pls, x_label.c_str(), y_label.c_str(), title.c_str());
    std::vector<std::string> names;
    for (const PlotSeries& s : series) {
      std::vector<double> x, y;
      for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
        if (std::isfinite(s.x[k]) && std::isfinite(s.y[k]))
          x.push_back(s.x[k]), y.push_back(s.y[k]);
      pls.scol0(kFree, s.rgb[0], s.rgb[1], s.rgb[2]);
      pls.col0(kFree);
      pls.width(2.0);
      polyline(pls, x, y);
      pls.width(1.0);
      if (s.markers)
        for (std::size_t k = 0; k < x.size(); ++k) marker(pls, x[k], y[k]);
    }
    // Legend: a short line in each series' colour and its name.
    pls.vpor(0, 1, 0, 1);
    pls.wind(0, 1, 0, 1);
    pls.schr(0, 0.68);
    double ly = 0.88;
    for (const PlotSeries& s : series) {
      pls.scol0(kFree, s.rgb[0], s.rgb[1], s.rgb[2]);
      pls.col0(kFree);
      pls.width(3.0);
      segment(pls, 0.70, ly + 0.008, 0.73, ly + 0.008);
      pls.width(1.0);
      pls.col0(kBlack);
      pls.ptex(0.74, ly, 1, 0, 0, s.name.c_str());
      ly -= 0.045;
    }
  });
}

std::vector<std::string> write_compression_plots(const CompressionRun& run,
                                                 const MacroAnalysis& macro,
                                                 const std::vector<std::size_t>& idx,
                                                 const std::vector<std::string>& names,
                                                 double strong_fraction, double slab,
                                                 const fs::path& out, const CurveNotes& notes) {
  std::vector<std::string> files;
  // Stress-strain curve with the typical points and, when given, the measured curve.
  {
    double e1 = 0, s1 = 0;
    std::vector<double> x, y;
    for (const CurvePoint& p : run.curve) {
      e1 = std::max(e1, p.strain);
      s1 = std::max(s1, p.stress * 1e-6);
      x.push_back(p.strain);
      y.push_back(std::max(0.0, p.stress * 1e-6));
    }
    const ExperimentComparison* measured = macro.experiment ? &*macro.experiment : nullptr;
    if (measured)
      for (std::size_t k = 0; k < measured->stress.size(); ++k) {
        e1 = std::max(e1, measured->strain_measured[k]);
        s1 = std::max(s1, measured->stress[k] * 1e-6);
      }
    for (const auto& [e, sref] : notes.reference) {
      e1 = std::max(e1, e);
      s1 = std::max(s1, sref * 1e-6);
    }
    render(out / "stress_strain.png", 960, 600, [&](plstream& pls) {
      pls.schr(0, 0.8);
      pls.vpor(0.09, 0.72, 0.12, 0.90);
      pls.wind(0, std::max(e1 * 1.05, 1e-3), 0, std::max(s1 * 1.08, 1e-3));
      frame(pls, "axial strain #ge [-]", "vertical stress #gs [MPa]",
            "Confined compression: platen stress vs strain");
      pls.col0(kBlue);
      pls.width(2.0);
      polyline(pls, x, y);
      pls.width(1.0);
      if (!notes.caption.empty()) {
        pls.col0(kBlack);
        pls.mtex("t", 0.6, 0.0, 0.0, notes.caption.c_str());
      }
      pls.col0(kGreen);
      for (const auto& [e, sref] : notes.reference) marker(pls, e, sref * 1e-6, "◆");
      if (measured) {
        pls.col0(kOrange);
        for (std::size_t k = 0; k < measured->stress.size(); ++k)
          marker(pls, measured->strain_measured[k], measured->stress[k] * 1e-6, "■");
      }
      // The labels placed so far: their boxes in world units (strain span, stress span).
      struct Box {
        double lo, hi, bottom, top;
      };
      std::vector<Box> placed;
      for (const TypicalPoint& t : macro.typical) {
        pls.col0(kRed);
        marker(pls, t.strain, t.stress * 1e-6);
        char b[64];
        std::snprintf(b, sizeof b, "%s (%.3f, %.2f MPa)", t.name.c_str(), t.strain,
                      t.stress * 1e-6);
        // Right of the point in the left third of the axis, left of it elsewhere: a label
        // ending at a point near zero strain ran off the frame ("A (0.016, ..." lost its A).
        const double x_range = std::max(e1 * 1.05, 1e-3);
        const bool left_part = t.strain < 0.35 * x_range;
        // The label's box: about 1/70 of the axis per character at this size and width, a
        // text height of 5 % of the stress axis, and margins.
        const double w = 0.016 * x_range * static_cast<double>(std::strlen(b));
        const double lo = left_part ? t.strain : t.strain - w,
                     hi = left_part ? t.strain + w : t.strain, h = 0.05 * s1;
        // Just above the point, else the first of a line higher, just below (clear of the
        // zero-stress axis), two lines higher, ... that runs into no label placed before: C
        // and D at similar stresses (or D below C after a drop) wrote through each other.
        const double p = t.stress * 1e-6;
        double y = p + 0.035 * s1;
        for (double offset : {0.035, 0.095, -0.085, 0.155, -0.145, 0.215, 0.275}) {
          const double c = p + offset * s1;
          if (c < 0.02 * s1) continue;
          bool clear = true;
          for (const Box& q : placed)
            clear = clear && (hi < q.lo || lo > q.hi || c + h < q.bottom || c > q.top);
          if (clear) {
            y = c;
            break;
          }
        }
        pls.ptex(t.strain, y, 1, 0, left_part ? 0.0 : 1.0, b);
        // A label moved off its place just above the point is tied to it by a leader: D
        // below and left of its point read as the label of the study's point next to it.
        // (ptex centres the text on y; the label ends at the point's strain.)
        if (y > p + 0.05 * s1)
          segment(pls, t.strain, y - 0.02 * s1, t.strain, p + 0.02 * s1);
        else if (y < p)
          segment(pls, t.strain, y + 0.02 * s1, t.strain, p - 0.02 * s1);
        placed.push_back({lo, hi, y, y + h});
      }
      // Legend and moduli at the right.
      pls.vpor(0, 1, 0, 1);
      pls.wind(0, 1, 0, 1);
      double ly = 0.86;
      pls.col0(kBlue);
      pls.width(3.0);
      segment(pls, 0.745, ly + 0.008, 0.78, ly + 0.008);
      pls.width(1.0);
      pls.col0(kBlack);
      pls.ptex(0.79, ly, 1, 0, 0, "simulation");
      ly -= 0.045;
      pls.col0(kRed);
      marker(pls, 0.762, ly + 0.008);
      pls.col0(kBlack);
      pls.ptex(0.79, ly, 1, 0, 0, "typical points A, B, ...");
      ly -= 0.045;
      if (!notes.reference.empty()) {
        pls.col0(kGreen);
        marker(pls, 0.762, ly + 0.008, "◆");
        pls.col0(kBlack);
        pls.ptex(0.79, ly, 1, 0, 0, notes.reference_name.c_str());
        ly -= 0.045;
      }
      if (measured) {
        pls.col0(kOrange);
        marker(pls, 0.762, ly + 0.008, "■");
        pls.col0(kBlack);
        pls.ptex(0.79, ly, 1, 0, 0, "measured");
        ly -= 0.045;
        char b[80];
        std::snprintf(b, sizeof b, "(E#dR#u max %.1f %%)", 100 * measured->max_error);
        pls.ptex(0.79, ly, 1, 0, 0, b);
        ly -= 0.045;
      }
      ly -= 0.02;
      // No subscript in the heading: its E_s sat on the first modulus line.
      std::vector<std::string> lines = {"secant moduli:"};
      for (const ModulusInterval& m : macro.moduli) {
        char b[80];
        std::snprintf(b, sizeof b, "%.1f-%.1f MPa: %.0f MPa", m.stress_lo * 1e-6,
                      m.stress_hi * 1e-6, m.modulus * 1e-6);
        lines.push_back(b);
      }
      side_text(pls, 0.745, ly, lines);
    });
    files.push_back("stress_strain.png");
  }
  std::vector<const StateSnapshot*> st;
  std::vector<std::size_t> seen;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::string f = "force_chains_" + core::file_stem(names[k]) + ".png";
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

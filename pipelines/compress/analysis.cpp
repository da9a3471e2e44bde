#include "pipelines/compress/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pipelines {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int third_of(double z, double h) { return std::clamp(static_cast<int>(3.0 * z / h), 0, 2); }

/// Volume of the part of a sphere (centre height zc, radius r) between z0 and z1.
double sphere_slab_volume(double zc, double r, double z0, double z1) {
  const double a = std::max(z0, zc - r) - zc, b = std::min(z1, zc + r) - zc;
  if (b <= a) return 0.0;
  // Integral of pi (r^2 - t^2) dt from a to b.
  return std::numbers::pi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
}
}  // namespace

double strain_at_stress(const std::vector<CurvePoint>& c, double stress) {
  for (std::size_t k = 1; k < c.size(); ++k)
    if (c[k].stress >= stress) {
      const double s0 = c[k - 1].stress, s1 = c[k].stress;
      const double f = s1 > s0 ? std::clamp((stress - s0) / (s1 - s0), 0.0, 1.0) : 1.0;
      return c[k - 1].strain + f * (c[k].strain - c[k - 1].strain);
    }
  return kNaN;
}

std::vector<double> tangent_modulus(const std::vector<CurvePoint>& c, double hw) {
  std::vector<double> out(c.size(), 0.0);
  std::size_t lo = 0, hi = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    while (c[lo].strain < c[k].strain - hw) ++lo;
    while (hi + 1 < c.size() && c[hi + 1].strain <= c[k].strain + hw) ++hi;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(hi - lo + 1);
    for (std::size_t j = lo; j <= hi; ++j) {
      sx += c[j].strain;
      sy += c[j].stress;
      sxx += c[j].strain * c[j].strain;
      sxy += c[j].strain * c[j].stress;
    }
    const double den = n * sxx - sx * sx;
    out[k] = den > 0 ? (n * sxy - sx * sy) / den : 0.0;
  }
  return out;
}

std::vector<std::size_t> piecewise_breakpoints(const std::vector<double>& x_in,
                                               const std::vector<double>& y_in, int breaks) {
  const std::size_t stride = std::max<std::size_t>(1, (x_in.size() + 199) / 200);
  std::vector<double> x, y;
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < x_in.size(); k += stride) {
    x.push_back(x_in[k]);
    y.push_back(y_in[k]);
    idx.push_back(k);
  }
  const int n = static_cast<int>(x.size()), segs = breaks + 1;
  constexpr int kMin = 3;
  if (breaks < 1 || n < segs * kMin) return {};
  std::vector<double> px(n + 1, 0), py(n + 1, 0), pxx(n + 1, 0), pxy(n + 1, 0), pyy(n + 1, 0);
  for (int k = 0; k < n; ++k) {
    px[k + 1] = px[k] + x[k];
    py[k + 1] = py[k] + y[k];
    pxx[k + 1] = pxx[k] + x[k] * x[k];
    pxy[k + 1] = pxy[k] + x[k] * y[k];
    pyy[k + 1] = pyy[k] + y[k] * y[k];
  }
  auto sse = [&](int a, int b) {  // rows [a, b)
    const double m = b - a, sx = px[b] - px[a], sy = py[b] - py[a], sxx = pxx[b] - pxx[a],
                 sxy = pxy[b] - pxy[a], syy = pyy[b] - pyy[a];
    const double vxx = sxx - sx * sx / m, vxy = sxy - sx * sy / m, vyy = syy - sy * sy / m;
    return vxx > 0 ? std::max(0.0, vyy - vxy * vxy / vxx) : std::max(0.0, vyy);
  };
  const double inf = std::numeric_limits<double>::infinity();
  // cost[s][b]: best fit of rows [0, b) with s segments; from[s][b]: start of the last one.
  std::vector<std::vector<double>> cost(segs + 1, std::vector<double>(n + 1, inf));
  std::vector<std::vector<int>> from(segs + 1, std::vector<int>(n + 1, 0));
  cost[0][0] = 0;
  for (int s = 1; s <= segs; ++s)
    for (int b = s * kMin; b <= n; ++b)
      for (int a = (s - 1) * kMin; a <= b - kMin; ++a) {
        if (cost[s - 1][a] == inf) continue;
        const double v = cost[s - 1][a] + sse(a, b);
        if (v < cost[s][b]) {
          cost[s][b] = v;
          from[s][b] = a;
        }
      }
  std::vector<std::size_t> out;
  int b = n;
  for (int s = segs; s > 1; --s) {
    b = from[s][b];
    out.push_back(idx[b]);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<std::pair<double, double>> read_experimental_csv(const std::filesystem::path& f) {
  std::ifstream in(f);
  if (!in) throw std::runtime_error(f.string() + ": cannot open the experimental curve");
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(f.string() + ": empty file");
  std::vector<std::string> head;
  {
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ',')) {
      c.erase(0, c.find_first_not_of(" \t\r"));
      c.erase(c.find_last_not_of(" \t\r") + 1);
      head.push_back(c);
    }
  }
  int is = -1, ie = -1;
  double unit = 1.0;
  for (int k = 0; k < static_cast<int>(head.size()); ++k) {
    if (head[k] == "stress_MPa") is = k, unit = 1e6;
    if (head[k] == "stress_Pa") is = k, unit = 1.0;
    if (head[k] == "strain") ie = k;
  }
  if (is < 0 || ie < 0)
    throw std::invalid_argument(
        f.string() + ": line 1: need columns 'stress_MPa' (or 'stress_Pa') and 'strain'");
  std::vector<std::pair<double, double>> out;
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ',')) cells.push_back(c);
    try {
      out.push_back({std::stod(cells.at(is)) * unit, std::stod(cells.at(ie))});
    } catch (const std::exception&) {
      throw std::invalid_argument(f.string() + ": line " + std::to_string(ln) + ": '" + line +
                                  "' is not two numbers");
    }
  }
  return out;
}

ExperimentComparison compare_with_experiment(const std::vector<CurvePoint>& curve,
                                             const std::vector<std::pair<double, double>>& exp) {
  ExperimentComparison c;
  double sum = 0;
  for (const auto& [stress, strain] : exp) {
    if (!(strain > 0)) continue;
    const double sim = strain_at_stress(curve, stress);
    if (!std::isfinite(sim)) continue;
    const double er = std::abs(strain - sim) / strain;
    c.stress.push_back(stress);
    c.strain_measured.push_back(strain);
    c.strain_simulated.push_back(sim);
    c.relative_error.push_back(er);
    c.max_error = std::max(c.max_error, er);
    sum += er;
  }
  c.mean_error = c.relative_error.empty() ? kNaN : sum / c.relative_error.size();
  if (c.relative_error.empty()) c.max_error = kNaN;
  return c;
}

std::vector<StressDrop> find_stress_drops(const std::vector<CurvePoint>& curve, double min_fraction,
                                          double min_stress) {
  std::vector<StressDrop> drops;
  if (curve.empty()) return drops;
  std::size_t peak = 0, low = 0;
  auto close = [&] {
    const CurvePoint &a = curve[peak], &b = curve[low];
    if (a.stress < min_stress || b.stress > (1.0 - min_fraction) * a.stress) return;
    StressDrop d;
    d.row_peak = peak;
    d.row_low = low;
    d.strain_peak = a.strain;
    d.strain_low = b.strain;
    d.stress_peak = a.stress;
    d.stress_low = b.stress;
    d.floor_stress_peak = a.stress_bottom;
    d.floor_stress_low = b.stress_bottom;
    d.elastic_peak = a.elastic;
    d.elastic_low = b.elastic;
    d.kinetic_peak = a.kinetic;
    for (std::size_t k = peak; k <= low; ++k)
      d.kinetic_max = std::max(d.kinetic_max, curve[k].kinetic);
    drops.push_back(d);
  };
  for (std::size_t i = 1; i < curve.size(); ++i) {
    if (curve[i].stress > curve[peak].stress) {
      close();
      peak = low = i;
    } else if (curve[i].stress < curve[low].stress) {
      low = i;
    }
  }
  close();
  return drops;
}

std::vector<StressDrop> reported_stress_drops(const std::vector<CurvePoint>& curve) {
  return curve.empty() ? std::vector<StressDrop>{}
                       : find_stress_drops(curve, 0.1, 10 * curve.front().stress);
}

std::string stress_drop_reading(const StressDrop& d) {
  const double platen_fall = d.stress_peak > 0 ? 1.0 - d.stress_low / d.stress_peak : 0.0;
  const double floor_fall =
      d.floor_stress_peak > 0 ? 1.0 - d.floor_stress_low / d.floor_stress_peak : 0.0;
  return floor_fall >= 0.5 * platen_fall ? "skeleton" : "platen";
}

MacroAnalysis analyse_macro(const std::vector<CurvePoint>& curve, const std::vector<double>& breaks,
                            int typical_points) {
  MacroAnalysis m;
  if (curve.empty()) return m;
  std::vector<double> limits{0.0};
  const double final_stress = curve.back().stress;
  // Intervals above the final stress are left out; the last one ends at the final stress.
  for (double b : breaks)
    if (b < final_stress) limits.push_back(b);
  if (final_stress > limits.back()) limits.push_back(final_stress);
  for (std::size_t k = 0; k + 1 < limits.size(); ++k) {
    ModulusInterval iv;
    iv.stress_lo = limits[k];
    iv.stress_hi = limits[k + 1];
    iv.strain_lo = k == 0 ? 0.0 : strain_at_stress(curve, iv.stress_lo);
    iv.strain_hi = k + 2 == limits.size() && limits[k + 1] == final_stress
                       ? curve.back().strain
                       : strain_at_stress(curve, iv.stress_hi);
    iv.modulus =
        (std::isfinite(iv.strain_lo) && std::isfinite(iv.strain_hi) && iv.strain_hi > iv.strain_lo)
            ? (iv.stress_hi - iv.stress_lo) / (iv.strain_hi - iv.strain_lo)
            : kNaN;
    m.moduli.push_back(iv);
  }
  m.tangent = tangent_modulus(curve, 0.005);
  m.drops = reported_stress_drops(curve);
  std::vector<double> x, y;
  for (const CurvePoint& p : curve) {
    x.push_back(p.strain);
    y.push_back(p.stress);
  }
  const std::vector<std::size_t> bp = piecewise_breakpoints(x, y, typical_points);
  for (std::size_t k = 0; k < bp.size(); ++k) {
    TypicalPoint t;
    t.name = std::string(1, static_cast<char>('A' + k));
    t.row = bp[k];
    t.strain = curve[bp[k]].strain;
    t.stress = curve[bp[k]].stress;
    m.typical.push_back(t);
  }
  return m;
}

ParticleForces particle_forces(const std::vector<dem::ContactRecord>& contacts, int n_bodies) {
  ParticleForces p;
  p.resultant.assign(n_bodies, dem::Vec3{});
  p.magnitude_sum.assign(n_bodies, 0.0);
  p.contacts.assign(n_bodies, 0);
  for (const dem::ContactRecord& c : contacts) {
    const double f = dem::norm(c.force);
    // c.force acts on i; its reaction -c.force on j (a wall has no body).
    p.resultant[c.body_i] += c.force;
    p.magnitude_sum[c.body_i] += f;
    ++p.contacts[c.body_i];
    if (c.body_j >= 0) {
      p.resultant[c.body_j] -= c.force;
      p.magnitude_sum[c.body_j] += f;
      ++p.contacts[c.body_j];
    }
  }
  return p;
}

TrackedMotion tracked_motion(const std::vector<TrajectorySample>& samples, double h0) {
  TrackedMotion m;
  // First and last sample of each body (samples are in step order).
  std::vector<std::pair<std::int32_t, std::pair<dem::Vec3, dem::Vec3>>> ends;
  std::vector<std::int32_t> index;  // body id -> position in `ends`, -1 if absent
  for (const TrajectorySample& s : samples) {
    if (s.body >= static_cast<std::int32_t>(index.size())) index.resize(s.body + 1, -1);
    if (index[s.body] < 0) {
      index[s.body] = static_cast<std::int32_t>(ends.size());
      ends.push_back({s.body, {s.position, s.position}});
    }
    ends[index[s.body]].second.second = s.position;
  }
  for (const auto& [body, e] : ends) {
    const int t = third_of(e.first.z, h0);
    const dem::Vec3 d = e.second - e.first;
    ++m.count[t];
    m.max_displacement[t] = std::max(m.max_displacement[t], dem::norm(d));
    m.mean_displacement[t] += dem::norm(d);
    m.mean_vertical_displacement[t] += d.z;
  }
  for (int t = 0; t < 3; ++t)
    if (m.count[t]) {
      m.mean_displacement[t] /= m.count[t];
      m.mean_vertical_displacement[t] /= m.count[t];
    }
  return m;
}

std::vector<std::int32_t> choose_tracked(const std::vector<dem::Vec3>& pos, int count,
                                         double slab) {
  std::vector<std::int32_t> cand;
  for (std::size_t b = 0; b < pos.size(); ++b)
    if (std::abs(pos[b].y) <= 0.5 * slab) cand.push_back(static_cast<std::int32_t>(b));
  std::stable_sort(cand.begin(), cand.end(),
                   [&](std::int32_t a, std::int32_t b) { return pos[a].z < pos[b].z; });
  std::vector<std::int32_t> out;
  const std::size_t m = cand.size();
  if (count <= 0) return out;
  if (m <= static_cast<std::size_t>(count)) {
    out = cand;
  } else {
    // The middles of `count` equal runs of the height ranks.
    for (int k = 0; k < count; ++k) out.push_back(cand[(2 * k + 1) * m / (2 * count)]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

MicroState analyse_state(const StateSnapshot& s, const CompressionRun& run, double strong_fraction,
                         int height_bins) {
  MicroState m;
  m.label = s.label;
  m.strain = s.strain;
  m.stress = s.stress;
  // The bed height of the state (H0 (1 - strain), the platen's height under a full platen).
  const double H = run.initial_height > 0 ? run.initial_height * (1.0 - s.strain) : s.platen_z;
  m.height = H;
  double fsum = 0;
  std::set<std::pair<int, int>> touching;
  for (const dem::ContactRecord& c : s.contacts) {
    const double f = dem::norm(c.force);
    if (c.wall >= 0) {
      m.max_wall_force = std::max(m.max_wall_force, f);
      continue;
    }
    if (!(c.normal_force > 0)) continue;
    m.max_force = std::max(m.max_force, f);
    touching.insert({std::min(c.body_i, c.body_j), std::max(c.body_i, c.body_j)});
  }
  const double strong_limit = strong_fraction * m.max_force;
  for (const dem::ContactRecord& c : s.contacts) {
    if (c.wall >= 0 || !(c.normal_force > 0)) continue;
    const double f = dem::norm(c.force);
    const int t = third_of(c.point.z, H);
    ++m.chains;
    ++m.chains_by_third[t];
    fsum += f;
    m.max_force_by_third[t] = std::max(m.max_force_by_third[t], f);
    if (f > strong_limit) {
      ++m.strong;
      ++m.strong_by_third[t];
    } else {
      ++m.weak;
    }
  }
  m.mean_force = m.chains ? fsum / m.chains : 0.0;
  m.pairs = static_cast<long>(touching.size());
  for (const dem::ContactRecord& c : s.contacts) {
    if (c.wall >= 0 || !(c.normal_force > 0)) continue;
    (dem::norm(c.force) > m.mean_force ? m.strong_mean : m.weak_mean) += 1;
  }
  const int nb = static_cast<int>(s.body_pos.size());
  m.coordination = nb ? 2.0 * touching.size() / nb : 0.0;
  // Resultant force directions.
  int n_res = 0;
  for (int b = 0; b < nb; ++b) {
    const dem::Vec3 f = s.body_contact_force[b];
    const double mag = dem::norm(f);
    if (!(mag > 0)) continue;
    ++n_res;
    const dem::Vec3 p = s.body_pos[b];
    const double rho = std::hypot(p.x, p.y);
    const double fr = rho > 0 ? (f.x * p.x + f.y * p.y) / rho : 0.0;
    m.resultant_mean += mag;
    m.resultant_mean_abs_cos += std::abs(f.z) / mag;
    if (std::abs(f.z) > std::abs(fr)) m.resultant_vertical_fraction += 1;
    if (fr > 0) m.resultant_outward_fraction += 1;
  }
  const ParticleForces pf = particle_forces(s.contacts, nb);
  for (int b = 0; b < nb; ++b) {
    if (pf.contacts[b] == 0) continue;
    const double r = dem::norm(pf.resultant[b]);
    ++m.particles_in_contact;
    m.particle_resultant_max = std::max(m.particle_resultant_max, r);
    m.particle_resultant_mean += r;
    m.particle_magnitude_sum_max = std::max(m.particle_magnitude_sum_max, pf.magnitude_sum[b]);
    m.particle_magnitude_sum_mean += pf.magnitude_sum[b];
  }
  if (m.particles_in_contact) {
    m.particle_resultant_mean /= m.particles_in_contact;
    m.particle_magnitude_sum_mean /= m.particles_in_contact;
  }
  if (n_res) {
    m.resultant_mean /= n_res;
    m.resultant_mean_abs_cos /= n_res;
    m.resultant_vertical_fraction /= n_res;
    m.resultant_outward_fraction /= n_res;
  }
  // Porosity by height: each body's exact volume spread over the slices in proportion to its
  // spheres' slab volumes (overlaps inside a clump would otherwise count twice).
  m.porosity_by_height.assign(height_bins, 0.0);
  const double dz = H / height_bins;
  std::vector<double> share(height_bins);
  for (int b = 0; b < nb; ++b) {
    std::fill(share.begin(), share.end(), 0.0);
    double total = 0;
    const int first = run.body_first_sphere.empty() ? 0 : run.body_first_sphere[b];
    const int count = run.body_sphere_count.empty() ? 0 : run.body_sphere_count[b];
    for (int sp = first; sp < first + count; ++sp) {
      const double zc = s.sphere_pos[sp].z, r = run.sphere_radius[sp];
      const int lo = std::clamp(static_cast<int>((zc - r) / dz), 0, height_bins - 1);
      const int hi = std::clamp(static_cast<int>((zc + r) / dz), 0, height_bins - 1);
      for (int bin = lo; bin <= hi; ++bin) {
        const double v = sphere_slab_volume(zc, r, bin * dz, (bin + 1) * dz);
        share[bin] += v;
        total += v;
      }
    }
    if (!(total > 0)) continue;
    const double vol = run.particles.particles[b].volume;
    for (int bin = 0; bin < height_bins; ++bin)
      m.porosity_by_height[bin] += vol * share[bin] / total;
  }
  for (double& v : m.porosity_by_height) v = 1.0 - v / (run.area * dz);
  return m;
}

MotionStats analyse_motion(const StateSnapshot& a, const StateSnapshot& b) {
  MotionStats m;
  m.from = a.label;
  m.to = b.label;
  int count[3] = {0, 0, 0};
  for (std::size_t k = 0; k < a.body_pos.size(); ++k) {
    const int t = third_of(a.body_pos[k].z, a.platen_z);
    const dem::Vec3 d = b.body_pos[k] - a.body_pos[k];
    const double len = dem::norm(d);
    ++count[t];
    m.max_displacement[t] = std::max(m.max_displacement[t], len);
    m.mean_displacement[t] += len;
    m.mean_vertical_displacement[t] += d.z;
    const double ang = rotation_angle(a.body_quat[k], b.body_quat[k]);
    m.max_rotation[t] = std::max(m.max_rotation[t], ang);
    m.mean_rotation[t] += ang;
  }
  const double dt = b.time - a.time;
  for (int t = 0; t < 3; ++t)
    if (count[t]) {
      m.mean_displacement[t] /= count[t];
      m.mean_vertical_displacement[t] /= count[t];
      m.mean_rotation[t] /= count[t];
      m.mean_angular_speed[t] = dt > 0 ? m.mean_rotation[t] / dt : 0.0;
    }
  return m;
}

double rotation_angle(const dem::Quat& a, const dem::Quat& b) {
  const dem::Quat d = b * dem::conjugate(a);
  return 2.0 * std::acos(std::clamp(std::abs(d.w), 0.0, 1.0));
}

std::size_t nearest_snapshot(const std::vector<StateSnapshot>& s, double strain) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < s.size(); ++k)
    if (std::abs(s[k].strain - strain) < std::abs(s[best].strain - strain)) best = k;
  return best;
}

}  // namespace pipelines

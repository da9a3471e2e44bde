#include "pipelines/compress/particle_factory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "clump/clump_template.hpp"
#include "core/clump_template.hpp"
#include "dem/inertia.hpp"
#include "pipelines/common/body_template.hpp"
#include "pipelines/common/hash.hpp"
#include "pipelines/common/output.hpp"

namespace pipelines {
namespace {

/// Uniform in [0, 1) from the top 53 bits (mt19937_64's output is fixed by the standard; the
/// standard distributions are not, so we do not use them).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform random rotation (Shoemake 1992).
dem::Quat random_rotation(std::mt19937_64& rng) {
  const double u1 = uniform01(rng), u2 = 2 * std::numbers::pi * uniform01(rng),
               u3 = 2 * std::numbers::pi * uniform01(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return dem::normalized({a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)});
}

/// Size d on [lo, hi] drawn by number with density ~ d^(n-4): inverse of its CDF.
double talbol_size(double lo, double hi, double n, double u) {
  const double k = n - 3.0;  // < 0
  const double a = std::pow(lo, k), b = std::pow(hi, k);
  return std::pow(a + u * (b - a), 1.0 / k);
}

/// Picks index k with probability w[k] / sum(w) from u in [0, 1).
int pick_weighted(const std::vector<double>& w, double u) {
  double sum = 0;
  for (double x : w) sum += x;
  double pick = u * sum;
  int k = 0;
  while (k + 1 < static_cast<int>(w.size()) && (pick >= w[k] || w[k] == 0)) {
    pick -= w[k];
    ++k;
  }
  return k;
}

std::string fmt_mm(double m) {
  std::ostringstream o;
  o << m * 1e3;
  return o.str();
}

/// What one (sieve class, shape) cell draws from.
struct CellPlan {
  double ratio = 0;
  std::vector<const UnitTemplate*> templates;
  std::vector<std::string> names;
  std::vector<double> weights;
  std::string source, fallback;
};

}  // namespace

UnitTemplate unit_template(const core::ClumpTemplateRecord& r, double density) {
  dem::BodyTemplate t = to_body_template(r);
  double I = 0, L = 0;
  if (r.source && r.source->dimensions_m[1] > 0) {
    I = r.source->dimensions_m[1];
    L = r.source->dimensions_m[0];
  } else {
    const dem::Vec3 e = template_half_extents(t);
    double ext[3] = {e.x, e.y, e.z};
    std::sort(ext, ext + 3);
    I = 2 * ext[1];
    L = 2 * ext[2];
  }
  if (!(I > 0)) throw std::invalid_argument("template '" + r.name + "' has no extent");
  UnitTemplate u;
  u.tmpl = scaled_template(t, 1.0 / I);
  u.length = L / I;
  if (!u.tmpl.has_mass_properties) {
    u.tmpl.mass = dem::sphere_union_mass_properties(u.tmpl.centers, u.tmpl.radii, density);
    u.tmpl.mass_density = density;
    u.tmpl.has_mass_properties = true;
  } else if (u.tmpl.mass_density > 0 && u.tmpl.mass_density != density) {
    const double f = density / u.tmpl.mass_density;
    u.tmpl.mass.mass *= f;
    for (double& v : u.tmpl.mass.inertia) v *= f;
    u.tmpl.mass_density = density;
  }
  return u;
}

core::ClumpTemplateRecord parametric_record(core::ShapeClass c, double elongation, double flatness,
                                            const TemplateFillSpec& fill, double density) {
  // Everything the template depends on goes into its cache key (and a version, bumped when
  // clump/'s surfaces or fill change).
  std::ostringstream key;
  key.precision(17);
  key << "gangue-factory-template/1 " << core::shape_name(c) << " " << elongation << " " << flatness
      << " " << fill.n_spheres << " " << fill.min_radius_ratio << " " << fill.prism_sides << " "
      << fill.rounding << " " << density;
  if (fill.accuracy > 0) key << " accuracy " << fill.accuracy;  // absent: the keys made before
  Hash h;
  h.add(key.str());
  const std::filesystem::path cached =
      fill.cache_dir.empty()
          ? std::filesystem::path()
          : fill.cache_dir / (std::string(core::shape_name(c)) + "_" + h.hex() + ".json");
  if (!cached.empty() && std::filesystem::exists(cached)) {
    try {
      return core::read_template_json(cached);
    } catch (const std::exception&) {
      // A damaged cache file is refilled below.
    }
  }
  clump::FillOptions fo;
  fo.n_spheres = fill.n_spheres;
  fo.min_radius_ratio = fill.min_radius_ratio;
  fo.target_iou = fill.accuracy;
  fo.refine_sweeps = 6;
  clump::ParametricOptions po;
  po.prism_sides = fill.prism_sides;
  po.rounding = fill.rounding;
  const double L = elongation, I = 1.0, S = flatness;
  core::ClumpTemplateRecord r =
      clump::to_record(clump::make_parametric_template(c, L, I, S, fo, po, density));
  r.fill->build_seconds = 0;  // keep the record (and its cache file) free of wall times
  if (!cached.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(fill.cache_dir, ec);
    if (!ec) {
      try {
        write_file_atomic(cached, core::template_to_json(r));
      } catch (const std::exception&) {
        // An unwritable cache only costs time.
      }
    }
  }
  // Round-trip through the file format so that a fresh fill and a cached one are the same
  // numbers (the writer keeps 17 digits: exact).
  return core::template_from_json(core::template_to_json(r), "parametric template");
}

dem::BodyTemplate sphere_template(double volume, double mass) {
  dem::BodyTemplate t;
  const double r = std::cbrt(3.0 * volume / (4.0 * std::acos(-1.0)));
  t.centers = {{0, 0, 0}};
  t.radii = {r};
  t.has_mass_properties = true;
  t.mass.volume = volume;
  t.mass.mass = mass;
  const double i0 = 0.4 * mass * r * r;
  t.mass.inertia = {i0, 0, 0, 0, i0, 0, 0, 0, i0};
  t.mass_density = mass / volume;
  return t;
}

std::array<ShapeSpec, core::kNumShapeClasses> default_shapes() {
  std::array<ShapeSpec, core::kNumShapeClasses> s;
  for (core::ShapeClass c : core::kShapeClasses) {
    const core::ShapeProportions p = core::default_proportions(c);
    s[static_cast<int>(c)].elongation = p.elongation;
    s[static_cast<int>(c)].flatness = p.flatness;
  }
  return s;
}

void validate(const FactorySpec& s) {
  validate(s.grading);
  if (!(s.target_mass > 0) || !std::isfinite(s.target_mass))
    throw std::invalid_argument("target mass = " + std::to_string(s.target_mass) +
                                " kg; must be > 0");
  if (!(s.cutoff > 0 && s.cutoff < s.grading.d_max))
    throw std::invalid_argument("fines cut-off = " + std::to_string(s.cutoff * 1e3) +
                                " mm; must be > 0 and below D (" +
                                std::to_string(s.grading.d_max * 1e3) + " mm)");
  double sum = 0;
  for (core::ShapeClass c : core::kShapeClasses) {
    const double r = s.shape_ratio[static_cast<int>(c)];
    if (!(r >= 0) || !std::isfinite(r))
      throw std::invalid_argument("shape ratio of '" + core::to_string(c) +
                                  "' = " + std::to_string(r) + "; ratios must be >= 0");
    sum += r;
  }
  if (!(sum > 0)) throw std::invalid_argument("shape ratios are all zero; give at least one > 0");
  for (core::ShapeClass c : core::kShapeClasses) {
    const ShapeSpec& sh = s.shapes[static_cast<int>(c)];
    if (sh.file_template) continue;
    if (!(sh.elongation >= 1) || !(sh.flatness > 0 && sh.flatness <= 1))
      throw std::invalid_argument("shape '" + core::to_string(c) +
                                  "': elongation L/I = " + std::to_string(sh.elongation) +
                                  " (must be >= 1), flatness S/I = " + std::to_string(sh.flatness) +
                                  " (must be in (0, 1])");
  }
  if (!(s.fill.n_spheres >= 1))
    throw std::invalid_argument("spheres per template = " + std::to_string(s.fill.n_spheres) +
                                "; must be >= 1");
  if (!(s.fill.min_radius_ratio > 0 && s.fill.min_radius_ratio <= 1))
    throw std::invalid_argument("smallest sphere / largest = " +
                                std::to_string(s.fill.min_radius_ratio) + "; must be in (0, 1]");
  for (const MeasuredSieve& m : s.measured) {
    double n = 0;
    for (int k = 0; k < core::kNumShapeClasses; ++k) {
      if (!(m.ratio[k] >= 0))
        throw std::invalid_argument("sieve class " + m.label + ": ratio of '" +
                                    core::to_string(core::ShapeClass(k)) +
                                    "' = " + std::to_string(m.ratio[k]) + "; must be >= 0");
      n += m.ratio[k];
      for (const TemplateChoice& t : m.templates[k])
        if (!(t.weight > 0))
          throw std::invalid_argument("sieve class " + m.label + ", template '" + t.name +
                                      "': weight " + std::to_string(t.weight) + "; must be > 0");
    }
    if (!(n > 0)) throw std::invalid_argument("sieve class " + m.label + " counts no particle");
  }
  if (!(s.density > 0)) throw std::invalid_argument("particle density must be > 0 kg/m^3");
}

ParticleSet make_particles(const FactorySpec& spec, std::uint64_t seed) {
  validate(spec);
  // Unit templates, each made once: measured ones by (sieve, shape, index), parametric ones
  // by class (with the proportions its fallback uses), file ones by class.
  std::vector<std::vector<std::vector<UnitTemplate>>> measured(spec.measured.size());
  for (std::size_t m = 0; m < spec.measured.size(); ++m) {
    measured[m].resize(core::kNumShapeClasses);
    for (int k = 0; k < core::kNumShapeClasses; ++k)
      for (const TemplateChoice& t : spec.measured[m].templates[k])
        measured[m][k].push_back(unit_template(t.record, spec.density));
  }
  std::array<std::optional<UnitTemplate>, core::kNumShapeClasses> parametric;
  auto parametric_of = [&](int k, bool measured_proportions) -> const UnitTemplate* {
    if (!parametric[k]) {
      const ShapeSpec& sh = spec.shapes[k];
      if (sh.file_template) {
        parametric[k] = unit_template(*sh.file_template, spec.density);
      } else {
        double e = sh.elongation, f = sh.flatness;
        if (measured_proportions && spec.measured_proportions[k])
          e = spec.measured_proportions[k]->elongation, f = spec.measured_proportions[k]->flatness;
        parametric[k] = unit_template(
            parametric_record(core::ShapeClass(k), e, f, spec.fill, spec.density), spec.density);
      }
    }
    return &*parametric[k];
  };

  ParticleSet out;
  std::mt19937_64 rng(seed);
  const std::vector<GradingClass> cls = grading_classes(spec.grading);

  // The cells of one resolved sieve class [lo, hi]: which measured sieve class holds it,
  // and per shape the templates it draws and the fallback taken.
  auto plan_cells = [&](double lo, double hi) {
    std::array<CellPlan, core::kNumShapeClasses> plan;
    const double mid = 0.5 * (lo + hi);
    int own = -1;
    for (std::size_t m = 0; m < spec.measured.size(); ++m) {
      const MeasuredSieve& ms = spec.measured[m];
      const bool unscaled = ms.lo == 0 && ms.hi == 0;
      if ((!unscaled && mid >= ms.lo && mid < ms.hi) || (unscaled && own < 0))
        own = static_cast<int>(m);
    }
    for (int k = 0; k < core::kNumShapeClasses; ++k) {
      CellPlan& p = plan[k];
      if (spec.measured.empty()) {
        p.ratio = spec.shape_ratio[k];
        p.source = spec.shapes[k].file_template ? "file" : "parametric";
        if (p.ratio > 0) {
          p.templates.push_back(parametric_of(k, false));
          p.names.push_back(spec.shapes[k].file_template ? spec.shapes[k].file_template->name
                                                         : core::to_string(core::ShapeClass(k)));
          p.weights.push_back(1.0);
        }
        continue;
      }
      p.ratio = own >= 0 ? spec.measured[own].ratio[k] : spec.shape_ratio[k];
      if (!(p.ratio > 0)) continue;
      int from = own >= 0 && !measured[own][k].empty() ? own : -1;
      const std::string why = own < 0 ? "no measured sieve class holds " + fmt_mm(lo) + "-" +
                                            fmt_mm(hi) + " mm (the library's total ratio); "
                                      : std::string();
      if (from < 0) {  // 1. the same shape in the nearest measured sieve class
        double best = 1e300;
        for (std::size_t m = 0; m < spec.measured.size(); ++m) {
          const MeasuredSieve& ms = spec.measured[m];
          if (measured[m][k].empty()) continue;
          const double d = ms.lo == 0 && ms.hi == 0 ? 1e299 : std::abs(0.5 * (ms.lo + ms.hi) - mid);
          if (d < best) best = d, from = static_cast<int>(m);
        }
        if (from >= 0)
          p.fallback = why + (own >= 0 ? "no measured template in its own cell; " : "") +
                       "templates of the same shape from sieve class " + spec.measured[from].label;
      }
      if (from >= 0) {
        p.source = "measured";
        for (std::size_t t = 0; t < measured[from][k].size(); ++t) {
          p.templates.push_back(&measured[from][k][t]);
          p.names.push_back(spec.measured[from].templates[k][t].name);
          p.weights.push_back(spec.measured[from].templates[k][t].weight);
        }
      } else {  // 2. the class's parametric surface, measured mean proportions if any
        const bool mp = spec.measured_proportions[k].has_value() && !spec.shapes[k].file_template;
        p.source = spec.shapes[k].file_template ? "file" : "parametric";
        p.fallback = why + (spec.shapes[k].file_template
                                ? "no measured template of this shape: the shapes." +
                                      core::to_string(core::ShapeClass(k)) + ".template file"
                                : std::string("no measured template of this shape: clump/'s "
                                              "parametric surface with the ") +
                                      (mp ? "measured mean" : "default") + " proportions");
        p.templates.push_back(parametric_of(k, mp));
        p.names.push_back(spec.shapes[k].file_template ? spec.shapes[k].file_template->name
                                                       : core::to_string(core::ShapeClass(k)));
        p.weights.push_back(1.0);
      }
    }
    return plan;
  };

  // Classes wholly below the cut-off are not resolved; their mass goes to the class that
  // contains the cut-off, which is resolved on [cutoff, upper] (keep_fraction), nowhere (drop),
  // or to every resolved class in proportion to its resolved mass (renormalize).
  const double passing_cutoff = passing_percent(spec.grading, spec.cutoff);
  const double renormalize =
      spec.fines == FinesPolicy::kRenormalize ? 100.0 / (100.0 - passing_cutoff) : 1.0;
  double fines_percent = 0;
  for (std::size_t c = 0; c < cls.size(); ++c) {
    ClassStats st;
    st.table_percent = cls[c].mass_percent;
    st.upper = cls[c].upper;
    st.lower = std::max(cls[c].lower, spec.cutoff);
    if (cls[c].upper <= spec.cutoff) {
      st.lower = st.upper = 0;
      fines_percent += cls[c].mass_percent;
      out.classes.push_back(st);
      continue;
    }
    double percent = cls[c].mass_percent;
    if (cls[c].lower < spec.cutoff)
      percent = spec.fines == FinesPolicy::kKeepFraction ? percent + fines_percent
                                                         : cls[c].passing_upper - passing_cutoff;
    percent *= renormalize;
    st.target_mass = spec.target_mass * percent / 100.0;
    const std::array<CellPlan, core::kNumShapeClasses> plan = plan_cells(st.lower, st.upper);
    std::vector<double> ratio(core::kNumShapeClasses);
    double ratio_sum = 0;
    for (int k = 0; k < core::kNumShapeClasses; ++k) ratio_sum += ratio[k] = plan[k].ratio;
    std::array<int, core::kNumShapeClasses> cell_index{};
    for (int k = 0; k < core::kNumShapeClasses; ++k) {
      cell_index[k] = static_cast<int>(out.cells.size());
      if (!(plan[k].ratio > 0)) continue;
      CellStats cs;
      cs.sieve_class = static_cast<int>(c);
      cs.lower = st.lower, cs.upper = st.upper;
      cs.shape = core::ShapeClass(k);
      cs.target_ratio = plan[k].ratio / ratio_sum;
      for (const std::string& n : plan[k].names) cs.templates.push_back({n, 0});
      cs.source = plan[k].source;
      cs.fallback = plan[k].fallback;
      out.cells.push_back(cs);
    }
    while (st.mass < st.target_mass) {
      // Shape by number, then one of the cell's templates by weight, then the size on the
      // Talbol curve within the class.
      const int k = pick_weighted(ratio, uniform01(rng));
      const int t = pick_weighted(plan[k].weights, uniform01(rng));
      const UnitTemplate& unit = *plan[k].templates[t];
      double d = talbol_size(st.lower, st.upper, spec.grading.n, uniform01(rng));
      const double unit_mass = unit.tmpl.mass.mass;
      const double remaining = st.target_mass - st.mass;
      bool last = false;
      if (unit_mass * d * d * d > remaining) {
        // The class is full: fit the last particle to the remainder if it stays in the class.
        const double d_fit = std::cbrt(remaining / unit_mass);
        if (d_fit >= st.lower) {
          d = d_fit;
        } else if (remaining > 0.5 * unit_mass * st.lower * st.lower * st.lower) {
          d = st.lower;
        } else {
          break;
        }
        last = true;
      }
      Particle p;
      p.sieve_class = static_cast<int>(c);
      p.shape = core::ShapeClass(k);
      p.size = d;
      p.length = unit.length * d;
      p.mass = unit_mass * d * d * d;
      p.volume = unit.tmpl.mass.volume * d * d * d;
      p.tmpl = static_cast<int>(out.templates.size());
      p.cell = cell_index[k];
      dem::BodyTemplate body;
      if (d < spec.sphere_below) {
        body = sphere_template(p.volume, p.mass);
        p.length = 2.0 * body.radii[0];
        out.n_sphere_particles += 1;
      } else {
        body = scaled_template(unit.tmpl, d);
      }
      body.name = plan[k].names[t];
      out.n_spheres += static_cast<long>(body.radii.size());
      out.templates.push_back(std::move(body));
      out.particles.push_back(p);
      out.shape_count[k] += 1;
      CellStats& cs = out.cells[p.cell];
      cs.count += 1;
      cs.mass += p.mass;
      cs.templates[t].second += 1;
      out.mass += p.mass;
      out.volume += p.volume;
      out.largest_length = std::max(out.largest_length, p.length);
      st.mass += p.mass;
      st.count += 1;
      if (last) break;
    }
    out.classes.push_back(st);
  }
  return out;
}

std::vector<Placement> place_particles(const ParticleSet& set, double radius, double height,
                                       std::uint64_t seed) {
  const std::size_t n = set.particles.size();
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  double r_max = 0;
  for (const dem::BodyTemplate& t : set.templates)
    for (double r : t.radii) r_max = std::max(r_max, r);
  const double h = 2.0 * r_max;
  auto cell = [&](double v) { return static_cast<long long>(std::floor(v / h)); };
  auto key = [](long long a, long long b, long long c) {
    return (a * 73856093LL) ^ (b * 19349663LL) ^ (c * 83492791LL);
  };
  struct Placed {
    dem::Vec3 p;
    double r;
  };
  std::unordered_map<long long, std::vector<Placed>> grid;
  auto clashes = [&](const dem::Vec3& p, double r) {
    const long long cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
    for (long long a = -1; a <= 1; ++a)
      for (long long b = -1; b <= 1; ++b)
        for (long long c = -1; c <= 1; ++c) {
          auto it = grid.find(key(cx + a, cy + b, cz + c));
          if (it == grid.end()) continue;
          for (const Placed& q : it->second) {
            const double s = r + q.r;
            if (dem::norm2(q.p - p) < s * s) return true;
          }
        }
    return false;
  };
  // Random order (shuffle by Fisher-Yates with our own uniform draws).
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  for (std::size_t i = n; i > 1; --i)
    std::swap(order[i - 1], order[std::size_t(uniform01(rng) * i)]);

  std::vector<Placement> out(n);
  std::vector<dem::Vec3> world;
  double z_top = 0;  // highest sphere top placed so far
  constexpr int kAttempts = 3000, kValidWanted = 12;
  for (std::size_t idx : order) {
    const dem::BodyTemplate& t = set.templates[set.particles[idx].tmpl];
    bool found = false;
    Placement best;
    double best_z = 1e300;
    int valid = 0;
    for (int attempt = 0; attempt < kAttempts && valid < kValidWanted; ++attempt) {
      const dem::Quat q = random_rotation(rng);
      world.resize(t.radii.size());
      double lat = 0, zlo = 0, zhi = 0;
      for (std::size_t s = 0; s < t.radii.size(); ++s) {
        world[s] = dem::rotate(q, t.centers[s]);
        lat = std::max(lat, std::hypot(world[s].x, world[s].y) + t.radii[s]);
        zlo = std::min(zlo, world[s].z - t.radii[s]);
        zhi = std::max(zhi, world[s].z + t.radii[s]);
      }
      const double zmin = -zlo, zmax = height - zhi;
      if (zmax < zmin) continue;
      const double zcap = std::min(zmax, z_top + (zhi - zlo) + h);
      const double rho_max = std::max(0.0, radius - lat);
      const double rho = rho_max * std::sqrt(uniform01(rng)),
                   phi = 2 * std::numbers::pi * uniform01(rng);
      const dem::Vec3 o{rho * std::cos(phi), rho * std::sin(phi),
                        zmin + (zcap - zmin) * uniform01(rng)};
      if (o.z >= best_z) continue;
      bool ok = true;
      for (std::size_t s = 0; s < t.radii.size() && ok; ++s) {
        const dem::Vec3 p = o + world[s];
        if (std::hypot(p.x, p.y) + t.radii[s] > radius || clashes(p, t.radii[s])) ok = false;
      }
      if (!ok) continue;
      ++valid;
      best = {o, q};
      best_z = o.z;
      found = true;
    }
    if (!found) {
      std::ostringstream s;
      s << "could not place particle " << idx << " (" << core::shape_name(set.particles[idx].shape)
        << ", I = " << set.particles[idx].size * 1e3 << " mm) without overlap in the fill cylinder "
        << "of radius " << radius * 1e3 << " mm and height " << height * 1e3
        << " mm; raise deposition.fill_height";
      throw std::runtime_error(s.str());
    }
    out[idx] = best;
    for (std::size_t s = 0; s < t.radii.size(); ++s) {
      const dem::Vec3 p = best.position + dem::rotate(best.orientation, t.centers[s]);
      grid[key(cell(p.x), cell(p.y), cell(p.z))].push_back({p, t.radii[s]});
      z_top = std::max(z_top, p.z + t.radii[s]);
    }
  }
  return out;
}

}  // namespace pipelines

#include "pipelines/compress/particle_factory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "dem/inertia.hpp"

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

/// A unit template of one class: intermediate dimension 1 m, mass properties at `density`.
struct UnitShape {
  dem::BodyTemplate tmpl;  ///< I = 1 m, with mass properties
  double length = 1;       ///< L of the unit template [m]
};

UnitShape unit_shape(ShapeClass c, const ShapeSpec& s, const TemplateResolution& res,
                     double density) {
  UnitShape u;
  if (s.file_template) {
    dem::BodyTemplate t = *s.file_template;
    const dem::Vec3 e = template_half_extents(t);
    double ext[3] = {e.x, e.y, e.z};
    std::sort(ext, ext + 3);
    t = scaled_template(t, 0.5 / ext[1]);  // intermediate full extent -> 1 m
    u.tmpl = t;
    u.length = 2 * ext[2] * (0.5 / ext[1]);
  } else {
    u.tmpl = make_shape_template(c, s.elongation, 1.0, s.flatness, res);
    u.length = 2 * template_half_extents(u.tmpl).x;
  }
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
  u.tmpl.name = std::string(shape_name(c));
  return u;
}

}  // namespace

std::array<ShapeSpec, kShapeClasses> default_shapes() {
  std::array<ShapeSpec, kShapeClasses> s;
  s[0].elongation = 1.4, s[0].flatness = 0.8;  // ellipsoid
  s[1].elongation = 1.6, s[1].flatness = 0.8;  // cone
  s[2].elongation = 1.6, s[2].flatness = 0.5;  // sheet
  s[3].elongation = 1.5, s[3].flatness = 0.7;  // prism
  s[4].elongation = 1.8, s[4].flatness = 0.9;  // cylinder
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
  for (int k = 0; k < kShapeClasses; ++k) {
    const double r = s.shape_ratio[k];
    if (!(r >= 0) || !std::isfinite(r))
      throw std::invalid_argument("shape ratio of '" + std::string(shape_name(ShapeClass(k))) +
                                  "' = " + std::to_string(r) + "; ratios must be >= 0");
    sum += r;
  }
  if (!(sum > 0)) throw std::invalid_argument("shape ratios are all zero; give at least one > 0");
  for (int k = 0; k < kShapeClasses; ++k) {
    const ShapeSpec& sh = s.shapes[k];
    if (sh.file_template) continue;
    if (!(sh.elongation >= 1) || !(sh.flatness > 0 && sh.flatness <= 1))
      throw std::invalid_argument("shape '" + std::string(shape_name(ShapeClass(k))) +
                                  "': elongation L/I = " + std::to_string(sh.elongation) +
                                  " (must be >= 1), flatness S/I = " + std::to_string(sh.flatness) +
                                  " (must be in (0, 1])");
  }
  if (!(s.density > 0)) throw std::invalid_argument("particle density must be > 0 kg/m^3");
}

ParticleSet make_particles(const FactorySpec& spec, std::uint64_t seed) {
  validate(spec);
  std::array<UnitShape, kShapeClasses> unit;
  for (int k = 0; k < kShapeClasses; ++k)
    unit[k] = unit_shape(ShapeClass(k), spec.shapes[k], spec.resolution, spec.density);
  double ratio_sum = 0;
  for (double r : spec.shape_ratio) ratio_sum += r;

  ParticleSet out;
  std::mt19937_64 rng(seed);
  const std::vector<GradingClass> cls = grading_classes(spec.grading);
  // Classes wholly below the cut-off are not resolved; their mass (keep_fraction) goes to the
  // class that contains the cut-off, which is resolved on [cutoff, upper].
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
      percent = spec.fines == FinesPolicy::kDrop
                    ? cls[c].passing_upper - passing_percent(spec.grading, spec.cutoff)
                    : percent + fines_percent;
    st.target_mass = spec.target_mass * percent / 100.0;
    while (st.mass < st.target_mass) {
      // Shape by number, then size on the Talbol curve within the class.
      double pick = uniform01(rng) * ratio_sum;
      int k = 0;
      while (k + 1 < kShapeClasses && (pick >= spec.shape_ratio[k] || spec.shape_ratio[k] == 0)) {
        pick -= spec.shape_ratio[k];
        ++k;
      }
      double d = talbol_size(st.lower, st.upper, spec.grading.n, uniform01(rng));
      const double unit_mass = unit[k].tmpl.mass.mass;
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
      p.shape = ShapeClass(k);
      p.size = d;
      p.length = unit[k].length * d;
      p.mass = unit_mass * d * d * d;
      p.volume = unit[k].tmpl.mass.volume * d * d * d;
      p.tmpl = static_cast<int>(out.templates.size());
      dem::BodyTemplate t = scaled_template(unit[k].tmpl, d);
      out.n_spheres += static_cast<long>(t.radii.size());
      out.templates.push_back(std::move(t));
      out.particles.push_back(p);
      out.shape_count[k] += 1;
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
      s << "could not place particle " << idx << " (" << shape_name(set.particles[idx].shape)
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

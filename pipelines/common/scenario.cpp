#include "pipelines/common/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <unordered_map>

#include "pipelines/common/body_template.hpp"

namespace pipelines {
namespace {

dem::Vec3 to_vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

dem::Quat read_orientation(const Config& cfg, const std::string& key) {
  if (cfg.has(key + ".orientation")) {
    const std::vector<double> q = cfg.numbers(key + ".orientation", Unit::kNone);
    if (q.size() != 4) cfg.fail(key + ".orientation", "expected a quaternion [w, x, y, z]");
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(n > 0)) cfg.fail(key + ".orientation", "the quaternion must not be zero");
    return dem::normalized({q[0], q[1], q[2], q[3]});
  }
  if (cfg.has(key + ".rotation")) {  // rotation vector: axis * angle
    return dem::quat_from_rotation_vector(to_vec(cfg.vec3(key + ".rotation", Unit::kAngle)));
  }
  return {};
}

dem::BodyState read_state(const Config& cfg, const std::string& key) {
  dem::BodyState s;
  s.position = to_vec(cfg.vec3(key + ".position", Unit::kLength));
  s.velocity = to_vec(cfg.vec3_or(key + ".velocity", Unit::kVelocity, {0, 0, 0}));
  s.angular_velocity =
      to_vec(cfg.vec3_or(key + ".angular_velocity", Unit::kAngularVelocity, {0, 0, 0}));
  s.orientation = read_orientation(cfg, key);
  return s;
}

int material_of(const Config& cfg, const dem::MaterialTable& m, const std::string& key) {
  const std::string name = cfg.string(key);
  try {
    return m.index(name);
  } catch (const std::invalid_argument& e) {
    cfg.fail(key, e.what());
  }
}

}  // namespace

dem::MaterialTable read_materials(const Config& cfg) {
  dem::MaterialTable table;
  const std::vector<std::string> names = cfg.table_keys("materials");
  if (names.empty()) throw ConfigError(cfg.source_of("materials") + ": no [materials.NAME] table");
  for (const std::string& name : names) {
    const std::string k = "materials." + name;
    dem::Material m;
    m.name = name;
    m.density = cfg.number(k + ".density", Unit::kDensity);
    m.youngs_modulus = cfg.number_or(k + ".youngs_modulus", Unit::kPressure, 0.0);
    m.shear_modulus = cfg.number_or(k + ".shear_modulus", Unit::kPressure, 0.0);
    m.poisson_ratio = cfg.number(k + ".poisson_ratio", Unit::kNone);
    try {
      table.add(m);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(cfg.source_of_table(k) + ": [" + k + "]: " + e.what());
    }
  }
  const std::size_t n = cfg.array_size("interactions");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string k = "interactions." + std::to_string(i);
    const std::vector<std::string> pair = cfg.strings(k + ".materials");
    if (pair.size() != 2) cfg.fail(k + ".materials", "expected two material names");
    int a = 0, b = 0;
    try {
      a = table.index(pair[0]);
      b = table.index(pair[1]);
    } catch (const std::invalid_argument& e) {
      cfg.fail(k + ".materials", e.what());
    }
    dem::Interaction c;
    c.restitution = cfg.number(k + ".restitution", Unit::kNone);
    c.static_friction = cfg.number(k + ".static_friction", Unit::kNone);
    c.rolling_friction = cfg.number_or(k + ".rolling_friction", Unit::kNone, 0.0);
    try {
      table.set_interaction(a, b, c);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(cfg.source_of_table(k) + ": [[interactions]] #" + std::to_string(i) + ": " +
                        e.what());
    }
  }
  return table;
}

std::vector<dem::Wall> read_walls(const Config& cfg, const dem::MaterialTable& materials) {
  std::vector<dem::Wall> walls;
  for (const std::string& name : cfg.table_keys("walls")) {
    const std::string k = "walls." + name;
    dem::Wall w;
    w.name = name;
    const std::string type = cfg.string(k + ".type");
    w.material = material_of(cfg, materials, k + ".material");
    if (type == "plane") {
      w.kind = dem::WallKind::kPlane;
      w.point = to_vec(cfg.vec3(k + ".point", Unit::kLength));
      w.normal = to_vec(cfg.vec3(k + ".normal", Unit::kNone));
      w.radius = cfg.number_or(k + ".radius", Unit::kLength, 0.0);
      w.thickness = cfg.number_or(k + ".thickness", Unit::kLength, 0.0);
      w.velocity = to_vec(cfg.vec3_or(k + ".velocity", Unit::kVelocity, {0, 0, 0}));
      if (cfg.has(k + ".servo_force")) {
        w.servo.enabled = true;
        w.servo.target_force = cfg.number(k + ".servo_force", Unit::kForce);
        w.servo.max_speed = cfg.number(k + ".servo_max_speed", Unit::kVelocity);
        w.servo.relaxation = cfg.number_or(k + ".servo_relaxation", Unit::kNone, 0.5);
      }
    } else if (type == "cylinder") {
      w.kind = dem::WallKind::kCylinder;
      w.point = to_vec(cfg.vec3_or(k + ".point", Unit::kLength, {0, 0, 0}));
      w.normal = to_vec(cfg.vec3_or(k + ".axis", Unit::kNone, {0, 0, 1}));
      w.radius = cfg.number(k + ".radius", Unit::kLength);
      w.length = cfg.number_or(k + ".length", Unit::kLength, 0.0);
      w.velocity = to_vec(cfg.vec3_or(k + ".velocity", Unit::kVelocity, {0, 0, 0}));
      const std::string side = cfg.string_or(k + ".side", "inner");
      if (side == "inner")
        w.side = dem::CylinderSide::kInner;
      else if (side == "outer")
        w.side = dem::CylinderSide::kOuter;
      else
        cfg.fail(k + ".side", "expected \"inner\" (default) or \"outer\"");
    } else {
      cfg.fail(k + ".type", "expected \"plane\" or \"cylinder\"");
    }
    w.mass = cfg.number_or(k + ".mass", Unit::kMass, 0.0);
    const std::size_t n_prog = cfg.array_size(k + ".program");
    for (std::size_t i = 0; i < n_prog; ++i) {
      const std::string pk = k + ".program." + std::to_string(i);
      w.program.push_back({cfg.number(pk + ".until", Unit::kTime),
                           to_vec(cfg.vec3(pk + ".velocity", Unit::kVelocity))});
    }
    const double len = dem::norm(w.normal);
    if (!(len > 0)) cfg.fail(k + (type == "plane" ? ".normal" : ".axis"), "must not be zero");
    w.normal *= 1.0 / len;
    try {
      dem::validate(w);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(cfg.source_of_table(k) + ": [" + k + "]: " + e.what());
    }
    walls.push_back(w);
  }
  return walls;
}

dem::Settings read_settings(const Config& cfg, const std::string& p) {
  dem::Settings s;
  s.gravity = to_vec(cfg.vec3_or(p + ".gravity", Unit::kAcceleration, {0, 0, -9.81}));
  s.dt = cfg.number_or(p + ".dt", Unit::kTime, 0.0);
  if (s.dt < 0) cfg.fail(p + ".dt", "must be > 0 s (or omitted for the Rayleigh estimate)");
  s.dt_fraction = cfg.number_or(p + ".dt_fraction", Unit::kNone, 0.2);
  if (!(s.dt_fraction > 0 && s.dt_fraction <= 1))
    cfg.fail(p + ".dt_fraction", "expected a value in (0, 1]");
  s.skin = cfg.number_or(p + ".skin", Unit::kLength, 0.0);
  if (s.skin < 0) cfg.fail(p + ".skin", "must be >= 0 m");
  const std::string rolling = cfg.string_or(p + ".rolling_model", "edem");
  if (rolling == "edem")
    s.rolling = dem::RollingModel::kEdemCdt;
  else if (rolling == "liggghts")
    s.rolling = dem::RollingModel::kLiggghtsCdt;
  else
    cfg.fail(p + ".rolling_model", "expected \"edem\" (default) or \"liggghts\"");
  // The batch kernel is the default: faster on every benchmark (bench/README.md); the scalar
  // law stays the reference.
  const std::string kernel = cfg.string_or(p + ".pair_kernel", "batch");
  if (kernel == "scalar")
    s.pair_kernel = dem::PairKernel::kScalar;
  else if (kernel == "batch")
    s.pair_kernel = dem::PairKernel::kBatch;
  else
    cfg.fail(p + ".pair_kernel",
             "expected \"batch\" (SIMD, default) or \"scalar\" (the reference)");
  return s;
}

std::vector<dem::Vec3> place_spheres_in_cylinder(const std::vector<double>& radii, dem::Vec3 base,
                                                 double cyl_r, double z_min, double z_max,
                                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double r_max = 0;
  for (double r : radii) r_max = std::max(r_max, r);
  const double h = 2.0 * r_max;
  std::unordered_map<long long, std::vector<int>> grid;
  auto key = [&](int a, int b, int c) {
    return ((long long)a * 73856093LL) ^ ((long long)b * 19349663LL) ^ ((long long)c * 83492791LL);
  };
  auto cell = [&](double v) { return static_cast<int>(std::floor(v / h)); };
  std::vector<dem::Vec3> pos;
  pos.reserve(radii.size());
  // Largest first places best; keep the caller's order in the result.
  std::vector<int> order(radii.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return radii[a] > radii[b]; });
  std::vector<dem::Vec3> placed(radii.size());
  for (int idx : order) {
    const double r = radii[idx];
    if (cyl_r - r <= 0 || z_max - z_min < 2 * r)
      throw std::runtime_error("a sphere of radius " + std::to_string(r) +
                               " m does not fit in the fill region");
    bool ok = false;
    for (int attempt = 0; attempt < 20000 && !ok; ++attempt) {
      const double rho = (cyl_r - r) * std::sqrt(u(rng)), phi = 2 * M_PI * u(rng);
      const dem::Vec3 p{base.x + rho * std::cos(phi), base.y + rho * std::sin(phi),
                        z_min + r + (z_max - z_min - 2 * r) * u(rng)};
      bool clash = false;
      const int cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
      for (int a = -1; a <= 1 && !clash; ++a)
        for (int b = -1; b <= 1 && !clash; ++b)
          for (int c = -1; c <= 1 && !clash; ++c) {
            auto it = grid.find(key(cx + a, cy + b, cz + c));
            if (it == grid.end()) continue;
            for (int o : it->second) {
              const double s = r + radii[o];
              if (dem::norm2(placed[o] - p) < s * s) {
                clash = true;
                break;
              }
            }
          }
      if (clash) continue;
      placed[idx] = p;
      grid[key(cx, cy, cz)].push_back(idx);
      ok = true;
    }
    if (!ok) {
      std::ostringstream s;
      s << "could not place " << radii.size()
        << " spheres without overlap in the cylinder of radius " << cyl_r
        << " m between z = " << z_min << " and " << z_max << " m; raise z_max";
      throw std::runtime_error(s.str());
    }
  }
  return placed;
}

DemScenario read_dem_scenario(const Config& cfg, std::uint64_t seed) {
  DemScenario s;
  s.settings = read_settings(cfg, "simulation");
  s.duration = cfg.number("simulation.duration", Unit::kTime);
  if (!(s.duration > 0)) cfg.fail("simulation.duration", "must be > 0 s");
  s.output_interval = cfg.number_or("simulation.output_interval", Unit::kTime, s.duration / 10);
  if (!(s.output_interval > 0)) cfg.fail("simulation.output_interval", "must be > 0 s");
  s.write_contacts = cfg.boolean_or("simulation.write_contacts", true);
  s.vtk = cfg.boolean_or("output.vtk", true);
  s.vtk_interval = cfg.number_or("output.vtk_interval", Unit::kTime, s.output_interval);
  if (!(s.vtk_interval > 0))
    cfg.fail("output.vtk_interval", "must be > 0 s (set output.vtk = false for no VTK)");
  s.vtk_contacts = cfg.boolean_or("output.vtk_contacts", true);
  if (cfg.has("start.state")) {
    s.start_state = cfg.path("start.state");
    if (!std::filesystem::is_regular_file(s.start_state))
      cfg.fail("start.state", "no such file: " + s.start_state.string());
  }
  s.materials = read_materials(cfg);
  s.walls = read_walls(cfg, s.materials);

  const std::size_t n_sph = cfg.array_size("spheres");
  for (std::size_t i = 0; i < n_sph; ++i) {
    const std::string k = "spheres." + std::to_string(i);
    SphereSpec sp;
    sp.radius = cfg.number(k + ".radius", Unit::kLength);
    if (!(sp.radius > 0)) cfg.fail(k + ".radius", "a radius must be > 0 m");
    sp.material = material_of(cfg, s.materials, k + ".material");
    sp.state = read_state(cfg, k);
    sp.fixed = cfg.boolean_or(k + ".fixed", false);
    s.spheres.push_back(sp);
  }

  const std::size_t n_fill = cfg.array_size("fill");
  for (std::size_t f = 0; f < n_fill; ++f) {
    const std::string k = "fill." + std::to_string(f);
    const long count = cfg.integer(k + ".count");
    if (count <= 0 || count > 2000000) cfg.fail(k + ".count", "expected 1 to 2,000,000 spheres");
    const double r_min = cfg.number(k + ".radius_min", Unit::kLength);
    const double r_max = cfg.number_or(k + ".radius_max", Unit::kLength, r_min);
    if (!(r_min > 0)) cfg.fail(k + ".radius_min", "a radius must be > 0 m");
    if (!(r_max >= r_min)) cfg.fail(k + ".radius_max", "must be >= radius_min");
    const int mat = material_of(cfg, s.materials, k + ".material");
    const dem::Vec3 base = to_vec(cfg.vec3_or(k + ".center", Unit::kLength, {0, 0, 0}));
    const double cyl_r = cfg.number(k + ".region_radius", Unit::kLength);
    if (!(cyl_r > 0)) cfg.fail(k + ".region_radius", "must be > 0 m");
    const double z0 = cfg.number(k + ".z_min", Unit::kLength);
    const double z1 = cfg.number(k + ".z_max", Unit::kLength);
    if (!(z1 > z0)) cfg.fail(k + ".z_max", "must be above z_min");
    const dem::Vec3 v = to_vec(cfg.vec3_or(k + ".velocity", Unit::kVelocity, {0, 0, 0}));
    std::mt19937_64 rng(seed + 7919 * f);
    std::uniform_real_distribution<double> u(r_min, r_max);
    std::vector<double> radii(count);
    for (double& r : radii) r = u(rng);
    std::vector<dem::Vec3> pos;
    try {
      pos = place_spheres_in_cylinder(radii, base, cyl_r, z0, z1, seed + 104729 * f);
    } catch (const std::runtime_error& e) {
      throw ConfigError(cfg.source_of_table(k) + ": [[fill]] #" + std::to_string(f) + ": " +
                        e.what());
    }
    for (long i = 0; i < count; ++i) {
      SphereSpec sp;
      sp.radius = radii[i];
      sp.material = mat;
      sp.state.position = pos[i];
      sp.state.velocity = v;
      s.spheres.push_back(sp);
    }
  }

  std::vector<std::string> template_names;
  for (const std::string& name : cfg.table_keys("templates")) {
    const std::string k = "templates." + name;
    const std::filesystem::path file = cfg.path(k + ".file");
    try {
      dem::BodyTemplate t = read_body_template(file);
      t.name = name;
      s.templates.push_back(std::move(t));
    } catch (const std::exception& e) {
      cfg.fail(k + ".file", e.what());
    }
    template_names.push_back(name);
  }
  const std::size_t n_clumps = cfg.array_size("clumps");
  for (std::size_t i = 0; i < n_clumps; ++i) {
    const std::string k = "clumps." + std::to_string(i);
    ClumpSpec c;
    const std::string name = cfg.string(k + ".template");
    auto it = std::find(template_names.begin(), template_names.end(), name);
    if (it == template_names.end())
      cfg.fail(k + ".template", "no [templates." + name + "] defined");
    c.tmpl = static_cast<int>(it - template_names.begin());
    c.material = material_of(cfg, s.materials, k + ".material");
    c.state = read_state(cfg, k);
    c.fixed = cfg.boolean_or(k + ".fixed", false);
    s.clumps.push_back(c);
  }
  if (s.spheres.empty() && s.clumps.empty()) {
    // Emptied by an override (`--set fill=[]`), or never there: the file.
    std::string where = cfg.origin();
    for (const char* table : {"spheres", "fill", "clumps"})
      if (cfg.source_of(table) != cfg.origin()) where = cfg.source_of(table);
    throw ConfigError(where + ": no particles: add [[spheres]], [[fill]] or [[clumps]]");
  }
  cfg.check_unused();
  return s;
}

dem::System build_system(const DemScenario& s) {
  dem::System sys(s.settings, s.materials);
  for (const dem::Wall& w : s.walls) sys.add_wall(w);
  for (const dem::BodyTemplate& t : s.templates) sys.add_template(t);
  for (const SphereSpec& sp : s.spheres) {
    const int b = sys.add_sphere(sp.radius, sp.material, sp.state);
    if (sp.fixed) sys.fix_body(b);
  }
  for (const ClumpSpec& c : s.clumps) {
    const int b = sys.add_clump(c.tmpl, c.material, c.state);
    if (c.fixed) sys.fix_body(b);
  }
  sys.initialize();
  return sys;
}

}  // namespace pipelines

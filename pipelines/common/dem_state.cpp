#include "pipelines/common/dem_state.hpp"

#include <sstream>
#include <stdexcept>

#include "pipelines/common/binary_file.hpp"

namespace pipelines {
namespace {

const BinaryFileKind& state_kind() {
  static const BinaryFileKind kind{{'G', 'A', 'N', 'G', 'U', 'E', 'S', 'T'},
                                   1,
                                   {sizeof(dem::Vec3), sizeof(dem::Quat), sizeof(long)},
                                   "state file",
                                   "gangue dem state file"};
  return kind;
}

template <class IO, class F>
void fields(IO& io, F& f) {
  io.put_or_get(f.n_bodies);
  io.put_or_get(f.n_spheres);
  io.put_or_get(f.n_walls);
  io.put_or_get(f.dt);
  io.put_or_get(f.sphere_radius);
  raw_state_fields(io, f.state);
}

std::string counts(std::uint64_t bodies, std::uint64_t spheres, std::uint64_t walls) {
  return std::to_string(bodies) + " bodies, " + std::to_string(spheres) + " spheres and " +
         std::to_string(walls) + " walls";
}

}  // namespace

void write_dem_state(const std::filesystem::path& file, const dem::System& sys) {
  DemStateFile f;
  f.n_bodies = static_cast<std::uint64_t>(sys.n_bodies());
  f.n_spheres = static_cast<std::uint64_t>(sys.n_spheres());
  f.n_walls = static_cast<std::uint64_t>(sys.n_walls());
  f.dt = sys.dt();
  f.sphere_radius = sys.sphere_radius();
  f.state = sys.raw_state();
  BinaryOut out;
  fields(out, f);
  write_framed_file(file, state_kind(), out.w.bytes());
}

DemStateFile read_dem_state(const std::filesystem::path& file) {
  const std::string payload = read_framed_file(file, state_kind());
  BinaryIn io{BinaryReader(payload, file, "state file")};
  DemStateFile f;
  fields(io, f);
  if (io.r.offset() != payload.size())
    throw std::runtime_error(file.string() + ": state file has trailing bytes (corrupt)");
  // The checksum passed, so a mismatch here is a writer's bug; refuse it all the same.
  const dem::System::RawState& s = f.state;
  const std::size_t nb = f.n_bodies, nw = f.n_walls;
  const bool bodies_ok = s.pos.size() == nb && s.vel.size() == nb && s.omega.size() == nb &&
                         s.angmom.size() == nb && s.force.size() == nb && s.torque.size() == nb &&
                         s.quat.size() == nb;
  const bool spheres_ok = f.sphere_radius.size() == f.n_spheres;
  const bool walls_ok = s.wall_points.size() == nw && s.wall_velocities.size() == nw;
  const bool springs_ok =
      s.pair_j.size() == s.pair_i.size() && s.pair_spring.size() == s.pair_i.size() &&
      s.wall_index.size() == s.wall_sphere.size() && s.wall_spring.size() == s.wall_sphere.size();
  if (!bodies_ok || !spheres_ok || !walls_ok || !springs_ok)
    throw std::runtime_error(file.string() + ": state file is corrupt (its arrays do not match " +
                             counts(f.n_bodies, f.n_spheres, f.n_walls) + ")");
  return f;
}

std::vector<std::string> restore_dem_state(dem::System& sys, const std::filesystem::path& file) {
  const DemStateFile f = read_dem_state(file);
  const auto nb = static_cast<std::uint64_t>(sys.n_bodies());
  const auto ns = static_cast<std::uint64_t>(sys.n_spheres());
  const auto nw = static_cast<std::uint64_t>(sys.n_walls());
  if (f.n_bodies != nb || f.n_spheres != ns || f.n_walls != nw)
    throw std::invalid_argument(file.string() + ": the state holds " +
                                counts(f.n_bodies, f.n_spheres, f.n_walls) +
                                ", the scenario builds " + counts(nb, ns, nw) +
                                "; start from a state of the same bodies and walls");
  for (std::size_t i = 0; i < f.sphere_radius.size(); ++i)
    if (f.sphere_radius[i] != sys.sphere_radius()[i]) {
      std::ostringstream s;
      s.precision(17);
      s << file.string() << ": sphere " << i << " has radius " << f.sphere_radius[i]
        << " m in the state, " << sys.sphere_radius()[i]
        << " m in the scenario; start from a state of the same bodies (a [[fill]] needs the "
           "same --seed)";
      throw std::invalid_argument(s.str());
    }
  // A wall's velocity is the scenario's to set (a second phase may move a platen), unless a
  // servo sets it from the force: its speed is state. Programs set theirs each step anyway.
  std::vector<dem::Vec3> scenario_velocity;
  for (const dem::Wall& w : sys.walls()) scenario_velocity.push_back(w.velocity);
  sys.restore(f.state);
  for (int w = 0; w < sys.n_walls(); ++w)
    if (!sys.walls()[w].servo.enabled) sys.set_wall_velocity(w, scenario_velocity[w]);
  std::vector<std::string> warnings;
  if (f.dt != sys.dt()) {
    std::ostringstream s;
    s.precision(17);
    s << file.string() << ": the state was written with dt = " << f.dt
      << " s, this run steps dt = " << sys.dt()
      << " s; the run continues, but not as the earlier run would have";
    warnings.push_back(s.str());
  }
  return warnings;
}

}  // namespace pipelines

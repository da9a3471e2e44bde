#pragma once
// A small hand-made CompressionRun (3 spheres in 2 bodies, 2 contacts) for the writers' tests.
#include "pipelines/compress/compression.hpp"

namespace pipelines::testing {

inline CompressionRun synthetic_run() {
  CompressionRun run;
  run.drum_radius = 0.03;
  run.area = M_PI * 0.03 * 0.03;
  run.initial_height = 0.02;
  run.mean_size = 0.01;
  run.sphere_radius = {0.004, 0.004, 0.005};
  run.sphere_body = {0, 0, 1};
  run.body_first_sphere = {0, 2};
  run.body_sphere_count = {2, 1};
  run.n_spheres = 3;
  run.particles.particles.resize(2);
  run.particles.particles[0].volume = 4e-7;
  run.particles.particles[1].volume = 5e-7;
  dem::Wall floor, drum, platen;
  drum.kind = dem::WallKind::kCylinder;
  drum.radius = 0.03;
  drum.length = 0.05;
  platen.point = {0, 0, 0.02};
  run.walls = {floor, drum, platen};
  run.floor_wall = 0, run.drum_wall = 1, run.platen_wall = 2;
  for (int k = 0; k < 2; ++k) {
    StateSnapshot s;
    s.label = k ? "final" : "initial";
    s.time = 0.01 * k;
    s.strain = 0.05 * k;
    s.stress = 1e6 * k;
    s.platen_z = 0.02 - 0.001 * k;
    s.body_pos = {{-0.004, 0, 0.005 - 0.0005 * k}, {0.006, 0, 0.012}};
    s.body_vel = {{0, 0, -0.01}, {0, 0, 0}};
    s.body_omega = {{0, 0, 1}, {0, 1, 0}};
    s.body_quat = {dem::Quat{}, dem::quat_from_rotation_vector({0, 0, 0.1 * k})};
    s.body_contact_force = {{0, 0, 10}, {0, 0, -10}};
    s.sphere_pos = {{-0.008, 0, 0.005}, {0, 0, 0.005}, {0.006, 0, 0.012}};
    dem::ContactRecord pair;
    pair.body_i = 1, pair.body_j = 0, pair.sphere_i = 2, pair.sphere_j = 1;
    pair.point = {0.003, 0, 0.008};
    pair.normal = {0, 0, 1};
    pair.force = {0, 0, 10.0 + k};
    pair.normal_force = 10.0 + k;
    dem::ContactRecord wall;
    wall.body_i = 0, wall.wall = 0, wall.sphere_i = 0;
    wall.point = {-0.008, 0, 0.001};
    wall.normal = {0, 0, 1};
    wall.force = {0, 0, 3};
    wall.normal_force = 3;
    s.contacts = {pair, wall};
    run.snapshots.push_back(s);
  }
  // Both bodies tracked, sampled three times 10 steps apart.
  run.tracked = {0, 1};
  run.trajectory_interval = 10;
  for (int k = 0; k < 3; ++k)
    for (std::int32_t b = 0; b < 2; ++b) {
      const dem::Vec3 p0 = run.snapshots[0].body_pos[b];
      run.trajectory.push_back({10L * k,
                                0.005 * k,
                                0.025 * k,
                                b,
                                p0 + dem::Vec3{0.0002 * k * b, 0, -0.00025 * k * (1 + b)},
                                {0, 0, 1.0 * b},
                                0.05});
    }
  for (int k = 0; k <= 20; ++k) {
    CurvePoint p;
    p.strain = 0.0025 * k;
    p.stress = 1e6 * (k / 20.0) * (k / 20.0);
    p.platen_z = 0.02 * (1 - p.strain);
    p.height = p.platen_z;
    run.curve.push_back(p);
  }
  return run;
}

}  // namespace pipelines::testing

#include <cstdlib>
#include <string>

namespace pipelines::testing {

/// A python3 that can `import vtk` (Debian's python3-vtk9 lives in /usr/bin/python3's
/// dist-packages; a pyenv python3 earlier on PATH does not see it), or "" if none.
inline std::string python_with_vtk() {
  for (const char* py : {"/usr/bin/python3", "python3"}) {
    const std::string cmd = std::string(py) + " -c 'import vtk' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

}  // namespace pipelines::testing

// gangue dem SCENARIO: runs a DEM scenario and writes its time history.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "pipelines/cli/commands.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/common/dem_output.hpp"
#include "pipelines/common/dem_state.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/common/scenario.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pipelines {
namespace {

struct DemArgs {
  std::string scenario;
  CommonOptions common;
  bool quiet = false;
};

void run_dem(const DemArgs& a) {
  apply_threads(a.common.threads);
  // Read and check everything before anything is written.
  const Config cfg = Config::load(a.scenario, a.common.set);
  const DemScenario scenario = read_dem_scenario(cfg, a.common.seed);
  dem::System sys = build_system(scenario);
  std::vector<std::string> start_warnings;
  if (!scenario.start_state.empty()) {
    try {
      start_warnings = restore_dem_state(sys, scenario.start_state);
    } catch (const std::exception& e) {
      cfg.fail("start.state", e.what());
    }
  }
  const double start_time = sys.time();
  const long start_step = sys.step_count();
  for (const std::string& w : sys.warnings()) std::cerr << "gangue dem: warning: " << w << "\n";
  for (const std::string& w : start_warnings) std::cerr << "gangue dem: warning: " << w << "\n";

  prepare_output_dir(a.common.out, a.common.force);
  write_file_atomic(a.common.out / "scenario.resolved.toml", cfg.resolved_toml());
  AtomicFile bodies(a.common.out / "bodies.csv");
  AtomicFile walls(a.common.out / "walls.csv");
  std::unique_ptr<AtomicFile> contacts;
  write_bodies_header(bodies.stream());
  write_walls_header(walls.stream());
  if (scenario.write_contacts) {
    contacts = std::make_unique<AtomicFile>(a.common.out / "contacts.csv");
    write_contacts_header(contacts->stream());
  }
  std::unique_ptr<DemVtkSeries> vtk;
  if (scenario.vtk) vtk = std::make_unique<DemVtkSeries>(a.common.out, scenario.vtk_contacts);
  auto record = [&] {
    write_bodies_rows(bodies.stream(), sys);
    write_walls_rows(walls.stream(), sys);
    if (contacts) write_contacts_rows(contacts->stream(), sys);
  };

  const long total_steps = std::lround(scenario.duration / sys.dt());
  const long out_every = std::max(1L, std::lround(scenario.output_interval / sys.dt()));
  const long vtk_every = std::max(1L, std::lround(scenario.vtk_interval / sys.dt()));
  record();
  if (vtk) vtk->write_frame(sys);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0;
  double stepping_s = 0;
  for (long done = 0; done < total_steps;) {
    // Step to the next CSV row or VTK frame, whichever comes first.
    long chunk = std::min(out_every - (done % out_every), total_steps - done);
    if (vtk) chunk = std::min(chunk, vtk_every - (done % vtk_every));
    const auto c0 = std::chrono::steady_clock::now();
    sys.step(static_cast<int>(chunk));
    const auto c1 = std::chrono::steady_clock::now();
    stepping_s += std::chrono::duration<double>(c1 - c0).count();
    done += chunk;
    if (done % out_every == 0 || done == total_steps) record();
    if (vtk && (done % vtk_every == 0 || done == total_steps)) vtk->write_frame(sys);
    if (!a.quiet && std::chrono::duration<double>(c1 - last_print).count() > 2.0) {
      const double rate = done / std::chrono::duration<double>(c1 - t0).count();
      std::cerr << "step " << done << "/" << total_steps << "  t = " << sys.time()
                << " s  contacts " << sys.n_pair_contacts() << "  left ~"
                << std::lround((total_steps - done) / rate) << " s\n";
      last_print = c1;
    }
  }
  bodies.commit();
  walls.commit();
  if (contacts) contacts->commit();
  write_dem_state(a.common.out / "state.bin", sys);

  const dem::Energy e = sys.energy();
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  nlohmann::json j;
  j["scenario"] = a.scenario;
  j["bodies"] = sys.n_bodies();
  j["spheres"] = sys.n_spheres();
  j["walls"] = sys.n_walls();
  j["dt_s"] = sys.dt();
  j["rayleigh_time_min_s"] = sys.rayleigh_time_min();
  j["steps"] = sys.step_count();
  if (!scenario.start_state.empty()) {
    j["start_state"] = scenario.start_state.string();
    j["start_time_s"] = start_time;
    j["start_step"] = start_step;
  }
  j["state_file"] = "state.bin";
  j["time_s"] = sys.time();
  j["threads"] = threads;
  j["stepping_wall_s"] = stepping_s;
  j["particle_steps_per_s"] =
      stepping_s > 0 ? sys.n_bodies() * double(total_steps) / stepping_s : 0.0;
  j["neighbour_rebuilds"] = sys.n_rebuilds();
  j["pair_contacts"] = sys.n_pair_contacts();
  j["memory_bytes"] = sys.memory_bytes();
  j["energy_J"] = {{"kinetic_translational", e.kinetic_translational},
                   {"kinetic_rotational", e.kinetic_rotational},
                   {"potential", e.potential},
                   {"elastic", e.elastic}};
  for (int w = 0; w < sys.n_walls(); ++w) {
    const dem::Vec3 f = sys.wall_force(w);
    j["wall_force_N"][sys.walls()[w].name] = {f.x, f.y, f.z};
  }
  if (vtk) {
    j["vtk_files"] = vtk->files();
    j["vtk_frames"] = vtk->frames();
  }
  std::vector<std::string> warnings = start_warnings;
  warnings.insert(warnings.end(), sys.warnings().begin(), sys.warnings().end());
  j["warnings"] = warnings;
  write_file_atomic(a.common.out / "summary.json", j.dump(2) + "\n");
  if (!a.quiet)
    std::cout << "gangue dem: " << sys.n_bodies() << " bodies, " << total_steps << " steps of "
              << sys.dt() << " s in " << stepping_s << " s ("
              << j["particle_steps_per_s"].get<double>() << " particle-steps/s); results in "
              << a.common.out.string() << "\n";
}

}  // namespace

void register_dem_command(CLI::App& app) {
  auto args = std::make_shared<DemArgs>();
  CLI::App* cmd = app.add_subcommand("dem", "run a DEM scenario (TOML) and write its time history");
  cmd->add_option("scenario", args->scenario, "scenario file (TOML, docs/scenario.md)")
      ->required()
      ->check(CLI::ExistingFile);
  add_common_options(*cmd, args->common, "out/dem", R"(simulation.duration="0.1 s")");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->callback([args] { run_dem(*args); });
}

}  // namespace pipelines

// gangue compress CONFIG: particle factory, deposition and the confined compression test.
// gangue compress --resume OUT: continues an interrupted run from OUT/checkpoint.bin.
// gangue compress CONFIG --deposit-only: deposition only, the bed saved to OUT/bed.bin;
// gangue compress CONFIG --from-bed BED: loads that bed with CONFIG's parameters.
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>

#include "pipelines/cli/commands.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/common/hash.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/compress/checkpoint.hpp"
#include "pipelines/compress/compress_report.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/compression.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCheckpointName = "checkpoint.bin";
constexpr const char* kBedName = "bed.bin";

struct CompressArgs {
  std::string config;
  fs::path resume;
  bool deposit_only = false;
  fs::path from_bed;
  CommonOptions common;
  bool quiet = false;
};

// SIGINT / SIGTERM: the first asks the run to write a checkpoint at the next row and stop;
// a second one ends the process at once (the last complete checkpoint stays on disk).
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  if (g_signal != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal = sig;
}

/// Installs the handlers for the lifetime of the object and restores the previous ones.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

std::uint64_t hash_of(const std::string& text) {
  Hash h;
  h.add(text);
  return h.h;
}

/// Runs (fresh or resumed), writes the results and removes the checkpoint they supersede.
/// An interruption exits with 128 + the signal number after the checkpoint is written.
void execute(const CompressArgs& a, const CompressSpec& spec, const fs::path& out,
             const RunIdentity& identity, const CompressCheckpoint* resume_from,
             bool fresh_dir = false, const CompressCheckpoint* bed_from = nullptr) {
  const bool quiet = a.quiet;
  const ProgressFn progress = [quiet](const std::string& s) {
    if (!quiet) std::cerr << "gangue compress: " << s << "\n";
  };
  RunControl control;
  control.checkpoint_file = out / kCheckpointName;
  control.identity = identity;
  control.stop_requested = [] { return g_signal != 0; };
  CompressionRun run;
  try {
    // Only the simulation turns a signal into a checkpoint; while the results are written a
    // signal ends the process as usual (each result file is atomic, the checkpoint stays).
    const SignalGuard guard;
    if (a.deposit_only) {
      control.checkpoint_file.clear();  // a deposition that stops is started again
      const DepositedBed bed = deposit_bed(spec, identity.seed, progress, &control);
      write_saved_bed(out / kBedName, bed, identity);
      if (!quiet)
        std::cout << "bed saved to " << (out / kBedName).string() << ": "
                  << bed.run.particles.particles.size() << " particles, " << bed.run.n_spheres
                  << " spheres, height " << bed.run.bed.height * 1e3 << " mm, porosity "
                  << bed.run.bed.porosity << ", " << bed.run.bed.wall_seconds
                  << " s of deposition\n";
      return;
    }
    run = resume_from ? resume_compression(spec, *resume_from, progress, &control)
          : bed_from  ? load_saved_bed(spec, *bed_from, a.from_bed, progress, &control)
                      : run_compression(spec, identity.seed, progress, &control);
  } catch (const RunInterrupted& e) {
    throw CommandExit(std::string("compress: ") + e.what() +
                          "; continue with: gangue compress --resume " + out.string(),
                      128 + static_cast<int>(g_signal));
  } catch (const dem::SimulationError& e) {
    // Keep the last checkpoint (the state before the failure can be inspected or resumed
    // with a build that fixes it) but say which configuration failed.
    throw std::runtime_error(identity.config_file + ": the simulation failed: " + e.what());
  } catch (const std::runtime_error& e) {
    // Placement impossible or deposition never settled: the configuration cannot succeed
    // as it is, so nothing of this run stays in the folder.
    std::error_code ec;
    fs::remove(out / kCheckpointName, ec);
    if (!resume_from) fs::remove(out / "config.resolved.toml", ec);
    if (fresh_dir) fs::remove(out, ec);  // only if empty
    throw std::runtime_error(identity.config_file + ": " + e.what());
  }
  const CompressReport report = write_compress_results(spec, run, identity.config_file, out);
  std::error_code ec;
  fs::remove(out / kCheckpointName, ec);  // the results are complete: nothing to resume
  if (!a.quiet) std::cout << report.text;
  if (!run.target_reached) std::cerr << "gangue compress: warning: " << run.stop_reason << "\n";
}

void run_compress(const CompressArgs& a) {
  apply_threads(a.common.threads);
  if (!a.resume.empty()) {
    if (!a.config.empty())
      throw std::runtime_error("--resume " + a.resume.string() + ": give either a CONFIG or " +
                               "--resume OUT, not both (the checkpoint names its configuration)");
    if (a.deposit_only || !a.from_bed.empty())
      throw std::runtime_error("--resume " + a.resume.string() +
                               ": --deposit-only and --from-bed start new runs; a resumed run "
                               "continues the way it was started");
    if (!a.common.set.empty())
      throw std::runtime_error("--resume " + a.resume.string() +
                               ": --set is refused (a resumed run keeps the configuration "
                               "it was started with)");
    const fs::path file = a.resume / kCheckpointName;
    if (!fs::exists(file))
      throw std::runtime_error(file.string() +
                               ": no checkpoint to resume (the run finished, or stopped before "
                               "its first checkpoint; start it again without --resume)");
    const CompressCheckpoint ck = read_checkpoint(file);
    const Config cfg = Config::load(ck.identity.config_file, ck.identity.overrides);
    const std::uint64_t h = hash_of(cfg.resolved_toml());
    if (h != ck.identity.config_hash)
      throw std::runtime_error(ck.identity.config_file +
                               ": the configuration changed since the checkpoint in " +
                               file.string() +
                               " was written; a resumed run needs the same configuration "
                               "(restore it, or start a new run)");
    const CompressSpec spec = read_compress_spec(cfg);
    execute(a, spec, a.resume, ck.identity, &ck);
    return;
  }
  if (a.config.empty())
    throw std::runtime_error("gangue compress: give a CONFIG file, or --resume OUT");
  if (a.deposit_only && !a.from_bed.empty())
    throw std::runtime_error("gangue compress: --deposit-only saves a bed, --from-bed " +
                             a.from_bed.string() + " loads one: give one of them");
  // Read and check everything before anything is written.
  const Config cfg = Config::load(a.config, a.common.set);
  const CompressSpec spec = read_compress_spec(cfg);
  std::unique_ptr<CompressCheckpoint> bed;
  if (!a.from_bed.empty()) bed = std::make_unique<CompressCheckpoint>(read_checkpoint(a.from_bed));
  const bool fresh_dir = !fs::exists(a.common.out);
  prepare_output_dir(a.common.out, a.common.force);
  const std::string resolved = cfg.resolved_toml();
  write_file_atomic(a.common.out / "config.resolved.toml", resolved);
  std::error_code ec;
  fs::remove(a.common.out / kCheckpointName, ec);  // a stale one from an earlier run (--force)
  RunIdentity identity;
  identity.config_file = fs::absolute(a.config).lexically_normal().string();
  identity.overrides = a.common.set;
  identity.config_hash = hash_of(resolved);
  identity.seed = bed ? bed->identity.seed : a.common.seed;  // a saved bed keeps its seed
  execute(a, spec, a.common.out, identity, nullptr, fresh_dir, bed.get());
}

}  // namespace

void register_compress_command(CLI::App& app) {
  auto args = std::make_shared<CompressArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compress", "graded gangue in the steel drum, deposited and compressed by the platen");
  cmd->add_option("config", args->config, "test configuration (TOML, docs/compress.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--resume", args->resume,
                  "continue the interrupted run in this results folder from its checkpoint.bin")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--deposit-only", args->deposit_only,
                "deposit the bed and save it to OUT/bed.bin, without loading it");
  cmd->add_option("--from-bed", args->from_bed,
                  "load this saved bed (of --deposit-only, same sample and seed) with CONFIG's "
                  "materials, contacts and loading, after letting it settle under them")
      ->check(CLI::ExistingFile);
  add_common_options(*cmd, args->common, "out/compress", R"(compression.rate="0.05 m/s")");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->callback([args] { run_compress(*args); });
}

}  // namespace pipelines

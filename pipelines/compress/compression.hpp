#pragma once
/// \file The confined compression test: factory -> deposition under gravity -> loading by the
/// top platen under displacement control, recording the stress-strain curve, quasi-static
/// checks (inertial number, kinetic / elastic energy) and states for the micro analysis.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/common/progress.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/run_records.hpp"

namespace pipelines {

/// Checkpointing and interruption of a run. Checkpoints are taken between deposition checks
/// and between curve rows, every spec.checkpoint interval, and when stop_requested() is true
/// (then the run throws RunInterrupted after writing it).
struct RunControl {
  std::filesystem::path checkpoint_file;  ///< empty: never write a checkpoint
  RunIdentity identity;
  std::function<bool()> stop_requested;  ///< polled at every checkpoint opportunity
};

/// Thrown after the checkpoint was written because stop_requested() returned true.
class RunInterrupted : public std::runtime_error {
 public:
  RunInterrupted(const std::string& what, std::filesystem::path checkpoint)
      : std::runtime_error(what), checkpoint(std::move(checkpoint)) {}
  std::filesystem::path checkpoint;
};

struct CompressCheckpoint;

/// A deposited bed: the system (platen still parked at the top) and the run so far.
struct DepositedBed {
  dem::System system;
  CompressionRun run;
};

/// Factory, placement and deposition until the rms speed is below settle_speed.
/// \throws std::runtime_error (placement impossible, deposition never settles),
/// dem::SimulationError (numerical failure).
DepositedBed deposit_bed(const CompressSpec& spec, std::uint64_t seed,
                         const ProgressFn& progress = {}, const RunControl* control = nullptr);

/// Loads a deposited bed (a copy may be loaded several times, e.g. at two rates) with
/// spec.loading. \throws dem::SimulationError.
CompressionRun load_bed(DepositedBed bed, const CompressSpec& spec, const ProgressFn& progress = {},
                        const RunControl* control = nullptr);

/// deposit_bed then load_bed.
CompressionRun run_compression(const CompressSpec& spec, std::uint64_t seed,
                               const ProgressFn& progress = {},
                               const RunControl* control = nullptr);

/// Continues a run from a checkpoint: rebuilds the particles and the system from `spec` and
/// the checkpoint's seed, restores the saved state and goes on where it stopped. With the
/// same thread count the result is bitwise the uninterrupted run's.
/// \throws std::runtime_error (the checkpoint does not match the system), RunInterrupted.
CompressionRun resume_compression(const CompressSpec& spec, const CompressCheckpoint& ck,
                                  const ProgressFn& progress = {},
                                  const RunControl* control = nullptr);

/// Content hash of the sample a system was built from: sphere radii and their bodies, the
/// drum radius and the floor. Two runs with equal hashes hold the same particles in the same
/// drum, so a saved bed may be restored into either.
std::uint64_t sample_hash(const CompressionRun& run);

/// The saved bed of `gangue compress --deposit-only`: a checkpoint at the start of loading
/// whose identity carries sample_hash(). Written atomically. \throws std::runtime_error.
void write_saved_bed(const std::filesystem::path& file, const DepositedBed& bed,
                     RunIdentity identity);

/// Loads a bed saved by write_saved_bed with the parameters of `spec` (materials, contact
/// laws, loading): rebuilds the sample from `spec` and the bed's seed, refuses a different
/// sample (sample_hash), restores the saved state, lets it settle again under spec's
/// parameters (the deposition rule: at least one check interval, until the rms speed is below
/// settle_speed) and measures the bed again, then loads it. A softer contact stiffness lowers
/// the bed under its own weight here, before H0 is taken. `bed_file` is named in errors and
/// in the run (CompressionRun::bed_file). \throws std::runtime_error (another sample, a file
/// that is not a saved bed), dem::SimulationError.
CompressionRun load_saved_bed(const CompressSpec& spec, const CompressCheckpoint& saved,
                              const std::filesystem::path& bed_file,
                              const ProgressFn& progress = {}, const RunControl* control = nullptr);

/// Bed height by the column rule of BedState::height [m].
double bed_height_columns(const std::vector<dem::Vec3>& sphere_pos,
                          const std::vector<double>& sphere_radius, double drum_radius);

}  // namespace pipelines

#pragma once
/// \file Checkpoints of a compression run (`gangue compress --resume`): the whole evolving DEM
/// state (bodies, contact history, wall positions), the results so far (bed, curve rows,
/// stored states, warnings) and the loop cursor, in one binary file written atomically
/// (temporary + rename), so a kill at any moment leaves the previous checkpoint intact.
///
/// What is not stored is rebuilt: the particles, templates and placement come again from the
/// configuration and the seed (deterministic), then the saved state is restored over them.
/// The file is tied to the configuration by a hash of its resolved text and to the build by
/// the sizes of the stored records; it is meant for the same executable on the same machine.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "pipelines/compress/run_records.hpp"

namespace pipelines {

/// Where a run is in its loops when the checkpoint is taken (always between curve rows or
/// between deposition checks, so no partial average is pending).
struct RunCursor {
  enum class Phase : std::uint8_t { kDeposition = 0, kLoading = 1 };
  Phase phase = Phase::kDeposition;
  double next_snapshot = 0;            ///< strain of the next stored state [-]
  std::uint64_t next_user = 0;         ///< index of the next analysis.stresses state
  double next_animation = 0;           ///< strain of the next animation frame [-]
  double deposition_wall_seconds = 0;  ///< wall time spent so far, over all sessions [s]
  double loading_wall_seconds = 0;     ///< [s]
  bool seated = false;   ///< the platen has carried the seating stress (the curve started)
  double seating_z = 0;  ///< platen height then [m]
  int seat_rows = 0;     ///< rows since, while the seating is being confirmed
  double servo_trim =
      0;  ///< stress control: the servo target's integral trim (next_servo_trim) [-]
  /// Deposition: the top has been levelled (compression.level_stress) and the bed is
  /// settling again.
  bool levelled = false;
};

struct CompressCheckpoint {
  RunIdentity identity;
  RunCursor cursor;
  dem::System::RawState dem;
  BedState bed;
  double initial_height = 0;  ///< [m] (loading phase)
  std::vector<CurvePoint> curve;
  std::vector<StateSnapshot> snapshots;
  std::vector<std::int32_t> tracked;         ///< tracked particles (CompressionRun::tracked)
  std::vector<TrajectorySample> trajectory;  ///< their paths so far
  std::vector<double> tracked_max_speed;     ///< running speed maxima [m/s]
  std::vector<std::string> warnings;
  std::vector<StateSnapshot> animation;  ///< loading animation frames so far
};

/// Writes atomically. \throws std::runtime_error naming the file.
void write_checkpoint(const std::filesystem::path& file, const CompressCheckpoint& ck);

/// \throws std::runtime_error naming the file: missing, not a gangue checkpoint, written by a
/// different build (record sizes), truncated or corrupt (checksum).
CompressCheckpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace pipelines

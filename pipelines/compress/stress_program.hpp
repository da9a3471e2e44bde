#pragma once
/// \file The stress program of a stress-controlled compression (`compression.control =
/// "stress"`): the platen's target stress as a function of program time, and the statistics
/// of each hold (mean stress at rest, overshoot, settling time, creep). Pure functions of
/// plain numbers; compression.cpp drives the servo platen with them, compress_summary.cpp
/// reports them. docs/compress.md describes the program.

#include <vector>

#include "pipelines/compress/run_records.hpp"

namespace pipelines {

/// One step of the program: the target rises to `stress` (at once, or linearly over
/// `ramp_time`), then is held for `hold` (counted from the moment the target reaches `stress`).
struct StressStep {
  double stress = 0;     ///< target platen stress [Pa], > 0, ascending over the steps
  double hold = 0;       ///< time the target is held [s], > 0
  double ramp_time = 0;  ///< time of the linear rise from the previous stress [s]; 0 = a jump
};

/// Where the program is at program time tau.
struct StressTarget {
  int step = -1;         ///< index of the current step; -1 = before the start
  double stress = 0;     ///< target platen stress [Pa]
  bool holding = false;  ///< the target has reached the step's stress (hold phase)
  bool done = false;     ///< tau is past the end of the last hold
};

/// Start, hold start and end of each step in program time [s] (step k starts where step
/// k - 1 ends).
struct StepTimes {
  double start = 0, hold_start = 0, end = 0;  ///< [s]
};
std::vector<StepTimes> step_times(const std::vector<StressStep>& program);

/// The target at program time tau [s] (tau = 0 when the platen first carries the seating
/// stress, `start_stress` [Pa]). During a ramp: linear from the previous step's stress.
/// \pre program not empty, validated (stresses > 0 ascending, holds > 0, ramp times >= 0).
StressTarget stress_target(const std::vector<StressStep>& program, double start_stress, double tau);

/// The stress band a hold counts as settled in: |stress - target| <= kSettleBand target.
constexpr double kSettleBand = 0.01;
/// The part of a hold (its last fraction) over which the stress at rest is averaged.
constexpr double kRestFraction = 0.25;

/// Integral trim of the servo platen's target during a hold. The servo (dem::ServoControl) is
/// proportional, and the bed creeps: to follow it the platen needs a speed, which a
/// proportional servo only gets from a standing error (docs/compress.md: -0.78 % at rest on
/// the test's small bed, and a +-0.3 % row-to-row ripple then left rows outside the 1 %
/// band). The servo is given target (1 + trim); each row of a hold whose relative error e is
/// within +-kTrimWindow moves trim by (row time / kTrimTime) e, trim staying within
/// +-kTrimLimit. Rows further off (the platen still closing in after a jump, or a collapse)
/// and ramps leave it alone: that error is not the standing offset, and learning it winds
/// the trim up into an overshoot. The rate is per time, not per row: rows of the small bed
/// come every 45 us, and a gain of 0.1 per row overshot it by 1.7 %.
constexpr double kTrimTime = 5e-3;  ///< [s]
constexpr double kTrimLimit = 0.05;
constexpr double kTrimWindow = 2 * kSettleBand;
/// The trim after a hold row of duration row_time [s] > 0 with mean stress row_stress [Pa]
/// against target [Pa] > 0.
double next_servo_trim(double trim, double row_stress, double target, double row_time);

/// What one hold step did, from the curve rows (their stress is averaged over the row).
struct HoldStats {
  int step = 0;
  double target = 0;             ///< [Pa]
  double hold = 0;               ///< hold time [s]
  double mean_stress = 0;        ///< mean row stress over the last kRestFraction of the hold [Pa]
  double error_percent = 0;      ///< 100 (mean_stress - target) / target [%]
  double overshoot_percent = 0;  ///< 100 max(0, peak stress of the step - target) / target [%]
  /// From the hold start to the first row after which every row of the hold stays within
  /// kSettleBand of the target [s]; NaN if the last row of the hold is outside the band.
  double settling_time = 0;
  double strain_settled = 0;  ///< strain at that row [-] (NaN if not settled)
  double strain_end = 0;      ///< strain at the hold's last row [-]
  double creep_strain = 0;    ///< strain_end - strain_settled [-] (NaN if not settled)
  int rows = 0;               ///< curve rows in the hold
  bool complete = false;      ///< the run reached the end of the hold
};

/// Statistics of every step the curve reached. Program time of a row = its time minus the
/// first row's (the seating row). Rows are taken at their end time.
std::vector<HoldStats> hold_statistics(const std::vector<StressStep>& program,
                                       const std::vector<CurvePoint>& curve);

}  // namespace pipelines

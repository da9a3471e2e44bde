#include "pipelines/compress/stress_program.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pipelines {
namespace {

// Two steps: a jump to 1 MPa held 10 ms, then a 20 ms ramp to 2 MPa held 5 ms.
std::vector<StressStep> two_steps() { return {{1e6, 0.010, 0.0}, {2e6, 0.005, 0.020}}; }

TEST(StressProgram, StepTimesChainTheRampsAndHolds) {
  const std::vector<StepTimes> t = step_times(two_steps());
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].start, 0.0);
  EXPECT_DOUBLE_EQ(t[0].hold_start, 0.0);
  EXPECT_DOUBLE_EQ(t[0].end, 0.010);
  EXPECT_DOUBLE_EQ(t[1].start, 0.010);
  EXPECT_DOUBLE_EQ(t[1].hold_start, 0.030);
  EXPECT_DOUBLE_EQ(t[1].end, 0.035);
}

TEST(StressProgram, TargetJumpsRampsLinearlyAndEnds) {
  const std::vector<StressStep> p = two_steps();
  const double seat = 5e3;
  EXPECT_DOUBLE_EQ(stress_target(p, seat, -1e-3).stress, seat);
  EXPECT_EQ(stress_target(p, seat, -1e-3).step, -1);
  const StressTarget a = stress_target(p, seat, 0.0);  // a jump: the step's stress at once
  EXPECT_EQ(a.step, 0);
  EXPECT_DOUBLE_EQ(a.stress, 1e6);
  EXPECT_TRUE(a.holding);
  const StressTarget b = stress_target(p, seat, 0.015);  // a quarter of the 20 ms ramp
  EXPECT_EQ(b.step, 1);
  EXPECT_FALSE(b.holding);
  EXPECT_NEAR(b.stress, 1.25e6, 1e-6);
  const StressTarget c = stress_target(p, seat, 0.032);
  EXPECT_TRUE(c.holding);
  EXPECT_DOUBLE_EQ(c.stress, 2e6);
  EXPECT_FALSE(c.done);
  const StressTarget d = stress_target(p, seat, 0.035);
  EXPECT_TRUE(d.done);
  EXPECT_DOUBLE_EQ(d.stress, 2e6);
}

// A synthetic step response sampled every 0.1 ms: sigma(t) = T (1 - e^{-t/tau} cos(w t)) with
// a creeping strain; overshoot, settling time and the mean at rest against their closed forms.
TEST(StressProgram, HoldStatisticsOfADampedStepResponse) {
  const double target = 1e6, tau = 2e-3, w = 2 * std::numbers::pi / 4e-3, hold = 0.05;
  const std::vector<StressStep> p{{target, hold, 0.0}};
  std::vector<CurvePoint> curve;
  for (int k = 0; k <= 505; ++k) {  // to just past the end of the hold
    CurvePoint c;
    c.time = 0.3 + k * 1e-4;  // the seating row is at loading time 0.3 s
    const double t = k * 1e-4;
    c.stress = target * (1 - std::exp(-t / tau) * std::cos(w * t));
    c.strain = 0.01 + 0.1 * t;
    curve.push_back(c);
  }
  const std::vector<HoldStats> h = hold_statistics(p, curve);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_TRUE(h[0].complete);
  EXPECT_NEAR(h[0].rows, 501, 1);  // rows 0..500, the last within rounding of the end
  // Peak of the first overshoot: d/dt = 0 at w t* = pi - atan(1 / (w tau)), where the stress is
  // T (1 + e^{-t*/tau} cos(atan(1 / (w tau)))) = 1.3867 T; the rows sample it every 0.1 ms.
  const double phi = std::atan(1 / (w * tau)), t_peak = (std::numbers::pi - phi) / w;
  EXPECT_NEAR(h[0].overshoot_percent, 100 * std::exp(-t_peak / tau) * std::cos(phi), 0.1);
  // Settled: the envelope e^{-t/tau} falls below 1 % at t = tau ln 100 = 9.2 ms; the last row
  // outside the band is at or before it, within one period.
  EXPECT_LE(h[0].settling_time, tau * std::log(100.0) + 1e-4);
  EXPECT_GT(h[0].settling_time, tau * std::log(100.0) - 4e-3);
  for (const CurvePoint& c : curve) {
    if (c.time - 0.3 >= h[0].settling_time - 1e-12) {
      EXPECT_LE(std::abs(c.stress - target), 0.01 * target);
    }
  }
  // At rest (last 25 %): the mean is the target to < 1e-9; creep = 0.1 (end - settling time).
  EXPECT_NEAR(h[0].error_percent, 0.0, 1e-4);
  EXPECT_NEAR(h[0].creep_strain, 0.1 * (hold - h[0].settling_time), 1e-4 * 0.1);
}

TEST(StressProgram, AHoldThatNeverSettlesHasNoSettlingTime) {
  const std::vector<StressStep> p{{1e6, 0.01, 0.0}};
  std::vector<CurvePoint> curve;
  for (int k = 0; k <= 100; ++k) {
    CurvePoint c;
    c.time = k * 1e-4;
    c.stress = 0.9e6;  // 10 % low throughout
    curve.push_back(c);
  }
  const std::vector<HoldStats> h = hold_statistics(p, curve);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_TRUE(std::isnan(h[0].settling_time));
  EXPECT_TRUE(std::isnan(h[0].creep_strain));  // no creep without a settled start
  EXPECT_NEAR(h[0].error_percent, -10.0, 1e-9);
  EXPECT_DOUBLE_EQ(h[0].overshoot_percent, 0.0);
}

TEST(StressProgram, ARunEndingDuringAHoldReportsItIncomplete) {
  const std::vector<StressStep> p = two_steps();
  std::vector<CurvePoint> curve;
  for (int k = 0; k <= 50; ++k) {  // to 5 ms: inside the first hold
    CurvePoint c;
    c.time = k * 1e-4;
    c.stress = 1e6;
    curve.push_back(c);
  }
  const std::vector<HoldStats> h = hold_statistics(p, curve);
  ASSERT_EQ(h.size(), 1u);  // the second step was never reached
  EXPECT_FALSE(h[0].complete);
}

// The trim removes a proportional servo's steady offset: a plant whose row mean is
// (1 + trim) target (1 - 0.8 %) converges to trim = 0.008 / 0.992 geometrically, at the rate
// 1 - g (1 - 0.008) per row with g = row time / kTrimTime; rows far off leave it alone, and
// it stays within its limit.
TEST(StressProgram, ServoTrimRemovesASteadyOffsetAndIsBounded) {
  const double target = 0.3e6, bias = 0.008, row = 0.05 * kTrimTime;
  double trim = 0;
  for (int k = 0; k < 600; ++k)
    trim = next_servo_trim(trim, (1 + trim) * target * (1 - bias), target, row);
  EXPECT_NEAR(trim, bias / (1 - bias), 1e-9);
  EXPECT_NEAR((1 + trim) * (1 - bias), 1.0, 1e-9);  // the row mean is the target
  EXPECT_DOUBLE_EQ(next_servo_trim(0, target * (1 - bias), target, row), 0.05 * bias);
  // Per time, not per row: two rows of half the time move it about as far as one.
  const double half = next_servo_trim(next_servo_trim(0, 0.99 * target, target, row / 2),
                                      0.99 * target, target, row / 2);
  EXPECT_NEAR(half, next_servo_trim(0, 0.99 * target, target, row), 1e-12);
  EXPECT_DOUBLE_EQ(next_servo_trim(0, 0.99 * target, target, 10 * kTrimTime), 0.01);  // gain <= 1
  // Far from the target (rising after a jump, a collapse) the trim does not move: no wind-up.
  EXPECT_DOUBLE_EQ(next_servo_trim(0.01, 0.0, target, row), 0.01);
  EXPECT_DOUBLE_EQ(next_servo_trim(0.01, 10 * target, target, row), 0.01);
  EXPECT_DOUBLE_EQ(next_servo_trim(0.0, (1 + 1.5 * kTrimWindow) * target, target, row), 0.0);
  // Within reach it stays within its limit.
  EXPECT_DOUBLE_EQ(next_servo_trim(kTrimLimit, 0.99 * target, target, row), kTrimLimit);
  EXPECT_DOUBLE_EQ(next_servo_trim(-kTrimLimit, 1.01 * target, target, row), -kTrimLimit);
}

}  // namespace
}  // namespace pipelines

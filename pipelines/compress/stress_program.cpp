#include "pipelines/compress/stress_program.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pipelines {

std::vector<StepTimes> step_times(const std::vector<StressStep>& program) {
  std::vector<StepTimes> t;
  double start = 0;
  for (const StressStep& s : program) {
    const double ramp_time = s.ramp_time;
    StepTimes st;
    st.start = start;
    st.hold_start = start + ramp_time;
    st.end = st.hold_start + s.hold;
    t.push_back(st);
    start = st.end;
  }
  return t;
}

StressTarget stress_target(const std::vector<StressStep>& program, double start_stress,
                           double tau) {
  StressTarget r;
  if (tau < 0) {
    r.stress = start_stress;
    return r;
  }
  double start = 0, previous = start_stress;
  for (std::size_t k = 0; k < program.size(); ++k) {
    const StressStep& s = program[k];
    const double ramp_time = s.ramp_time;
    const double end = start + ramp_time + s.hold;
    if (tau < end) {
      r.step = static_cast<int>(k);
      r.holding = tau >= start + ramp_time;
      r.stress =
          r.holding ? s.stress : previous + (s.stress - previous) * (tau - start) / ramp_time;
      return r;
    }
    start = end;
    previous = s.stress;
  }
  r.step = static_cast<int>(program.size()) - 1;
  r.stress = previous;
  r.holding = true;
  r.done = true;
  return r;
}

std::vector<HoldStats> hold_statistics(const std::vector<StressStep>& program,
                                       const std::vector<CurvePoint>& curve) {
  std::vector<HoldStats> out;
  if (curve.empty()) return out;
  const double t0 = curve.front().time;
  const std::vector<StepTimes> times = step_times(program);
  for (std::size_t k = 0; k < program.size(); ++k) {
    const StepTimes& st = times[k];
    const double target = program[k].stress;
    // Rows of the whole step (approach and hold) and of its hold; a row belongs to the step
    // whose interval (start, end] holds its end time.
    std::vector<std::size_t> step_rows, hold_rows;
    for (std::size_t r = 0; r < curve.size(); ++r) {
      const double tau = curve[r].time - t0;
      if (tau > st.start && tau <= st.end) step_rows.push_back(r);
      if (tau >= st.hold_start && tau <= st.end) hold_rows.push_back(r);
    }
    if (hold_rows.empty()) break;  // the run ended before this hold
    HoldStats h;
    h.step = static_cast<int>(k);
    h.target = target;
    h.hold = program[k].hold;
    h.rows = static_cast<int>(hold_rows.size());
    h.complete = curve.back().time - t0 >= st.end;
    double peak = -std::numeric_limits<double>::infinity();
    for (std::size_t r : step_rows) peak = std::max(peak, curve[r].stress);
    h.overshoot_percent = 100.0 * std::max(0.0, peak - target) / target;
    const double rest_from = st.end - kRestFraction * program[k].hold;
    double sum = 0;
    int n = 0;
    for (std::size_t r : hold_rows)
      if (curve[r].time - t0 >= rest_from) {
        sum += curve[r].stress;
        ++n;
      }
    h.mean_stress = n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
    h.error_percent = 100.0 * (h.mean_stress - target) / target;
    // Settled from the row after the last one outside the band.
    auto inside = [&](std::size_t r) {
      return std::abs(curve[r].stress - target) <= kSettleBand * target;
    };
    std::size_t first_settled = hold_rows.size();
    for (std::size_t q = hold_rows.size(); q-- > 0;) {
      if (!inside(hold_rows[q])) break;
      first_settled = q;
    }
    if (first_settled < hold_rows.size()) {
      const std::size_t r = hold_rows[first_settled];
      h.settling_time = curve[r].time - t0 - st.hold_start;
      h.strain_settled = curve[r].strain;
    } else {  // never settled: no settling time and no creep measured from it
      h.settling_time = std::numeric_limits<double>::quiet_NaN();
      h.strain_settled = std::numeric_limits<double>::quiet_NaN();
    }
    h.strain_end = curve[hold_rows.back()].strain;
    h.creep_strain = h.strain_end - h.strain_settled;
    out.push_back(h);
  }
  return out;
}

double next_servo_trim(double trim, double row_stress, double target, double row_time) {
  const double error = (target - row_stress) / target;
  if (std::abs(error) > kTrimWindow) return trim;  // still rising to the target, or a collapse
  const double gain = std::min(1.0, row_time / kTrimTime);
  return std::clamp(trim + gain * error, -kTrimLimit, kTrimLimit);
}

}  // namespace pipelines

#include "pipelines/compress/deposition.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pipelines {

double rms_speed(const dem::System& sys, double mass) {
  const dem::Energy e = sys.energy();
  return std::sqrt(2 * (e.kinetic_translational + e.kinetic_rotational) / mass);
}

double deposit_until_settled(dem::System& sys, const DepositionSpec& dep, double mass,
                             const std::string& phase, const ProgressFn& say,
                             const std::function<void(double)>& between_checks) {
  const auto t0 = SteadyClock::now();
  auto last_print = t0;
  const int n_check = std::max(1, static_cast<int>(std::lround(dep.check_interval / sys.dt())));
  double v = 0;
  while (sys.time() < dep.max_time) {
    sys.step(n_check);
    v = rms_speed(sys, mass);
    if (say && seconds_since(last_print) > 2.0) {
      say(phase + fmt(": t = %.3f s, rms speed %.4f m/s (stop below %.4f), %.0f s elapsed",
                      sys.time(), v, dep.settle_speed, seconds_since(t0)));
      last_print = SteadyClock::now();
    }
    if (sys.time() >= dep.min_time && v < dep.settle_speed) return v;
    if (between_checks) between_checks(v);
  }
  std::ostringstream s;
  s << "the " << phase << " did not settle within deposition.max_time = " << dep.max_time
    << " s (rms speed " << v << " m/s > deposition.settle_speed " << dep.settle_speed
    << " m/s); raise deposition.max_time or deposition.settle_speed";
  throw std::runtime_error(s.str());
}

}  // namespace pipelines

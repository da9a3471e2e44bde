#pragma once
/// \file Deposition under gravity, shared by the tests that fill a container with the sample
/// (compress's drum, repose's cylinder): step until the bodies' rms speed is below
/// deposition.settle_speed (docs/compress.md, "Deposition").

#include <functional>
#include <string>

#include "dem/system.hpp"
#include "pipelines/common/progress.hpp"
#include "pipelines/compress/sample_spec.hpp"

namespace pipelines {

/// The rms speed sqrt(2 (KE_translational + KE_rotational) / M) of the system [m/s].
/// Fixed bodies carry no kinetic energy, so `mass` is the moving bodies' total [kg].
/// \pre mass > 0
double rms_speed(const dem::System& sys, double mass);

/// Steps `sys` by dep.check_interval from its current time until, at or after dep.min_time,
/// the rms speed (of `mass`, see rms_speed) is below dep.settle_speed. `phase` names the
/// stage in progress lines and the error ("deposition", "filling"); `between_checks`, when
/// set, is called with the rms speed after every check that did not end the deposition.
/// \returns the rms speed at the end [m/s].
/// \throws std::runtime_error naming deposition.max_time when sys.time() reaches it unsettled.
double deposit_until_settled(dem::System& sys, const DepositionSpec& dep, double mass,
                             const std::string& phase, const ProgressFn& say,
                             const std::function<void(double)>& between_checks = {});

}  // namespace pipelines

#include "granflow/solver/soft_sphere/blowup_guard.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace granflow {

std::optional<std::string> find_blowup(const World& w, const KinematicsCheck& kin, const SafetyLimits& limits) {
  if (!kin.finite)
    return fmt::format("step {} (t = {:.6g}): grain {} has a non-finite position or velocity", w.step, w.time,
                       kin.fastest_grain);
  const double speed = std::sqrt(kin.max_speed2);
  if (speed > limits.max_speed)
    return fmt::format("step {} (t = {:.6g}): grain {} has speed {:.6g} > safety.max_speed = {:.6g}", w.step,
                       w.time, kin.fastest_grain, speed, limits.max_speed);
  const double d_min = 2.0 * kin.min_radius;
  if (w.stats.max_overlap > overlap_limit(limits, kin.min_radius))
    return fmt::format(
        "step {} (t = {:.6g}): grain {} has overlap {:.6g} <d> > safety.max_overlap = {:.6g} x d_min ({:.6g})",
        w.step, w.time, w.stats.max_overlap_grain, w.stats.max_overlap, limits.max_overlap_fraction, d_min);
  return std::nullopt;
}

}  // namespace granflow

#pragma once
// When an observer runs, kept apart from what it computes (HOOMD's Trigger): a period
// in steps, derived once from a period in simulated time.
#include <cmath>
#include <cstdint>

#include "granflow/core/step_count.hpp"

namespace granflow {

// The steps in `time` (>= 0) at step `dt`, rounded, and at most kMaxRunSteps: a longer
// time is "never" within a run, not an overflow.
inline std::uint64_t steps_in(double time, double dt) {
  const double steps = std::round(time / dt);
  return static_cast<std::uint64_t>(steps < kMaxRunSteps ? steps : kMaxRunSteps);
}

struct PeriodicTrigger {
  std::uint64_t period = 0;  // steps; 0 never fires

  static PeriodicTrigger from_interval(double interval, double dt) {
    if (!(interval > 0.0)) return {};
    const std::uint64_t steps = steps_in(interval, dt);
    return {steps < 1 ? 1 : steps};
  }
  bool operator()(std::uint64_t step) const { return period != 0 && step % period == 0; }
  // The first step after `step` at which it fires (never: the largest step).
  std::uint64_t next_after(std::uint64_t step) const {
    return period == 0 ? UINT64_MAX : (step / period + 1) * period;
  }
};

}  // namespace granflow

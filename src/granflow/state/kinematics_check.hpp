#pragma once
// What a kick of the grains saw, for the blow-up guard (solver/soft_sphere/integrator.hpp).
#include <cstdint>

namespace granflow {

// What the second half-kick saw: the fastest grain, for the blow-up guard.
struct KinematicsCheck {
  double max_speed2 = 0;     // (sqrt(g<d>))^2
  std::uint32_t fastest_grain = 0;  // id
  double min_radius = 1e300;  // smallest real grain (the overlap limit is a fraction of it)
  bool finite = true;        // false when a velocity or position is NaN/inf
  bool moved_near = false;   // some grain beyond the near list's displacement limit (when tested)
};

}  // namespace granflow

#pragma once
// The gravity-driven chute between sidewalls (SPEC.md §1, paper §2.1) as a function:
// spec in, world out, ready for prepare() and stepping.
#include <cstdint>

#include "granflow/core/stop_request.hpp"
#include "granflow/run/run_spec.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

// `stop`: a stop requested while the base is poured throws StopRequested.
World build_chute(const SimulationSpec& spec, const StopRequest* stop = nullptr);

// g = g (sin theta, 0, -cos theta).
Vec3 chute_gravity(double theta_deg);

}  // namespace granflow

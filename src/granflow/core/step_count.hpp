#pragma once
// The largest count of time steps anything here takes: 2^53, the step counts a double holds
// exactly. A run's duration (run/simulation.cpp) and a bumpy wall's pour
// (scene/bumpy_base.cpp) of more steps are refused; a trigger's period beyond it is "never"
// (measure/trigger.hpp).

namespace granflow {

inline constexpr double kMaxRunSteps = 9007199254740992.0;

}  // namespace granflow

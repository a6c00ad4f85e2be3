#pragma once
// The "forces" stage: gravity, then every contact of the Verlet list and every
// grain–wall contact, through the one contact law (contact/contact_model.hpp).
#include "granflow/state/world.hpp"

namespace granflow {

// The forces of the current state. step_forces, the step loop's, leaves the near entries'
// springs ahead of the Verlet list's (neighbor/near_list.hpp); compute_forces writes them back.
void compute_forces(World& w);
void step_forces(World& w);

}  // namespace granflow

#pragma once
// The "forces" stage: gravity, then every contact of the Verlet list and every
// grain–wall contact, through the one contact law (contact/contact_model.hpp).
#include "granflow/state/kinematics_check.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

// The forces of the current state. step_forces, the step loop's, leaves the near entries'
// springs ahead of the Verlet list's (neighbor/near_list.hpp); compute_forces writes them back.
void compute_forces(World& w);
void step_forces(World& w);

// step_forces, then the fused kick of integrator.hpp (kick_share_and_next_drift), in one
// parallel region: a thread kicks and drifts its grains as soon as their forces are final,
// without waiting for the other threads' (except in a team smaller than the force ranges,
// whose shares are not its ranges), so the stages' imbalances add up per thread instead of
// each ending in its own join. A team of as many threads as ranges goes further (the
// split-phase stage): a thread kicks the grains no other range adds to before it waits for
// the other ranges' rows at all. For a world without loaded bodies (their force is summed
// between the two). The same operations per grain in the same order: the same bits.
KinematicsCheck step_forces_and_kick(World& w);

}  // namespace granflow

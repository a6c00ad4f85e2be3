#pragma once
// One soft-sphere time step as named stages, in order:
//
//   integrate (first half-kick, drift) -> detect (neighbour list) -> forces
//   -> integrate (second half-kick) -> check (blow-up guard)
//
// The "measure" stage belongs to the run loop (run/), which calls its observers after
// each run of steps up to the next step one of them acts on (steps() below); contact
// dynamics shares detect and measure.
#include <cstdint>

#include "granflow/solver/soft_sphere/blowup_guard.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

// Prepares a world for stepping: builds the neighbour list and the forces F(t), with no
// tangential history advanced (dt = 0 in that evaluation).
void prepare(World& w);
// Advances one step; throws BlowUpError (the world then holds the bad state).
void step(World& w, const SafetyLimits& limits);
// Advances n steps, with the same bits as n calls of step. Between two of them nobody
// looks at the world, so each step's second half-kick and the next one's first half-kick
// and drift are one pass over the grains, done by each thread in the force stage's
// parallel region as soon as its grains' forces are final (force_stage.hpp,
// step_forces_and_kick; a world with loaded bodies takes the steps one by one). The run loop calls it up to its next observer.
// Throws BlowUpError as step does, with the world then part-way into the next step.
void steps(World& w, std::uint64_t n, const SafetyLimits& limits);

}  // namespace granflow

#pragma once
// The AVX2 level of lane_solve.hpp: a batch of eight lanes as two halves of four, one
// contact per lane of a 256-bit vector (CPUs without AVX-512), the first half then the
// second. Each half is a group of the schedule (width 4: contact_lanes.hpp) or half of one
// (width 8); either way its lanes touch disjoint grains, and solving the halves in order
// is the sequential sweep. Each lane does the scalar code's operations in its order,
// without FMA, so the bits are those of the other levels. A half with no contact is skipped.
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"

namespace granflow {

// Sweeps batches [first, last) as sweep_lanes does; with `check`, each active lane's check
// terms go to terms (one LaneTerms per batch).
void sweep_lanes_avx2(CdLanes* first, CdLanes* last, LaneTerms* terms, SolverVelocities& vel, double relax, bool check);

}  // namespace granflow

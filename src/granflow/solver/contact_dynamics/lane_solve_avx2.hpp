#pragma once
// The AVX2 level of lane_solve.hpp: a batch of eight lanes as two halves of four, one
// contact per lane of a 256-bit vector (CPUs without AVX-512). The lanes of a batch touch
// disjoint grains, so solving the halves one after the other is the eight-lane step; each
// lane does the scalar code's operations in its order, without FMA, so the bits are those
// of the other levels. A half with no contact is skipped (its residuals are 0).
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"
#include "granflow/solver/contact_dynamics/convergence_norms.hpp"

namespace granflow {

// Sweeps batches [first, last) as sweep_lanes does; with `check`, each lane's check sums go
// to lane[l] and its DVDVRR to residual (8 per batch).
void sweep_lanes_avx2(CdLanes* first, CdLanes* last, double* residual, SolverVelocities& vel, double relax, bool check,
                      CheckSums (&lane)[kLanes]);

}  // namespace granflow

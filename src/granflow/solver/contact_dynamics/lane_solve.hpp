#pragma once
// The local solve of local_solve.hpp on a batch of up to eight independent contacts
// (contact_lanes.hpp): with AVX-512, one contact per vector lane; with AVX2, the batch as
// two halves of four lanes (lane_solve_avx2.hpp); otherwise lane by lane with solve_contact
// itself.
//
// Every level gives the same bits. The vector code does each lane's operations in the
// scalar code's order, nothing is contracted to FMA (-ffp-contract=off), and the check
// sums are kept per lane at every level: lane l of a block sums its contacts' quantities in batch
// order, and the block's sums are the lanes' merged in lane order (convergence_norms.hpp).
// A lane's grain records (SolverGrain, 64 bytes: v, ω, 1/m, 1/I) are loaded whole and
// turned into field vectors (AVX-512: eight records transposed into eight vectors; AVX2:
// four records read as 128-bit pairs of fields and unpacked), and stored back the same
// way; a glued grain or a wall (1/m = 0) is read but never written.
#include "granflow/core/simd_level.hpp"
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"
#include "granflow/solver/contact_dynamics/convergence_norms.hpp"

namespace granflow {

// Sweeps batches [first, last) in order with relaxation ω; with `check`, adds the block's
// LMGC90 check quantities (lane sums merged in lane order) to `sums` and writes each lane's
// DVDVRR to `residual` (8 per batch, from the first batch's; 0 in the lanes not counted).
void sweep_lanes(SimdLevel level, CdLanes* first, CdLanes* last, double* residual, SolverVelocities& vel, double relax,
                 bool check, CheckSums& sums);

}  // namespace granflow

#pragma once
// The local solve of local_solve.hpp on the batches of contact_lanes.hpp: with AVX-512,
// eight independent contacts at once, one per vector lane; with AVX2, a batch as two
// groups of four lanes, the first then the second (lane_solve_avx2.hpp); otherwise lane by
// lane in lane order with solve_contact itself.
//
// Every level gives the same bits. The vector code does each lane's operations in the
// scalar code's order, and nothing is contracted to FMA (-ffp-contract=off). A checking
// sweep writes each lane's check terms (LaneTerms), which sum_terms adds in contact order,
// so the sums do not depend on the packing either (contact_lanes.hpp).
// A lane's grain records (SolverGrain, 64 bytes: v, ω, 1/m, 1/I) are loaded whole and
// turned into field vectors (AVX-512: eight records transposed into eight vectors; AVX2:
// four records read as 128-bit pairs of fields and unpacked), and stored back the same
// way; a glued grain or a wall (1/m = 0) is read but never written.
#include <cstddef>

#include "granflow/core/simd_level.hpp"
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"

namespace granflow {

// Sweeps block `block` of `lanes` (its batches in order) with relaxation ω; with `check`,
// writes each active lane's LMGC90 check terms to lanes.terms. Every level sweeps either
// width (the avx512 level sweeps groups of four with the avx2 code).
void sweep_lanes(SimdLevel level, ContactLanes& lanes, std::size_t block, SolverVelocities& vel, double relax,
                 bool check);

// The width pack_lanes uses at `level`: 4 for four-lane vectors, 8 otherwise (the scalar
// level sweeps lane by lane at either; 8 there lets a test compare the two widths).
constexpr int pack_width(SimdLevel level) { return level == SimdLevel::avx2 ? kLanes / 2 : kLanes; }

}  // namespace granflow

#pragma once
// Block solves of the grains that hold the error, wedged against immobile partners
// ("wedged grains").
//
// Why: some of the slowest steps of the shear cell wait for a grain sitting in a pocket of
// the bumpy bottom, pressed onto two to four glued grains (docs/performance.md, "Block
// solves of wedged grains"). When the laws of its contacts cannot all hold with every one
// of them sticking and closed (a gap bias on one, say), the contact-by-contact sweep moves
// the impulses toward the contact that must slide or open by a small, constant step per
// sweep, and the check waits for it; block_solve.hpp solves them together, exactly, in a
// few Newton iterations.
//
// What: at every check that does not stop, the blocks of the ContactSet (slab_order.hpp,
// colouring.hpp) whose largest DVDVRR is among the `count` largest give their contact of
// largest DVDVRR (CheckSums::max_dvdvrr_contact); each of its grains that has two to
// kMaxBlockContacts contacts in the blocks with an immobile partner (a glued grain or a
// wall: 1/m = 0) is chosen, once. Before the next sweep, each chosen grain's contacts with
// immobile partners are solved as a block, the impulses of its other contacts frozen, and
// its impulses and velocity written back where the solve takes. Once per check, not after
// every sweep: on the reference case both cut the same sweeps at 1.22× and 1.09× the time
// per step; and not in place of the sweep's solves of those contacts (a block Gauss–Seidel
// sweep): that was worse, 107 sweeps per step against 101.6 (docs/performance.md). The
// check is still on full sweeps and the loop stops only after one, so the verdict and the
// result are those of a nonlinear Gauss–Seidel loop, whose fixed points the block solve keeps.
//
// Determinism: the choice depends on the check's values and the contact order only (not on
// the lanes' packing), and the block solves run on one thread in the order chosen.
#include <cstdint>
#include <utility>
#include <vector>

#include "granflow/solver/contact_dynamics/block_solve.hpp"
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"
#include "granflow/solver/contact_dynamics/contact_set.hpp"
#include "granflow/solver/contact_dynamics/convergence_norms.hpp"

namespace granflow {

struct WedgedGrains {
  // the blocks' contacts with an immobile partner as (grain << 32 | contact), sorted: each
  // grain's run is its block, in contact order (not lane order, which depends on the
  // packing width); built at the step's first choice
  std::vector<std::uint64_t> immobile;
  bool indexed = false;
  // the chosen grains' runs in `immobile`, as (first, count)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chosen;
  std::vector<std::pair<double, std::uint32_t>> top;  // scratch of the choice: (DVDVRR, contact)
  std::uint64_t solves = 0, taken = 0, newton = 0;    // over the run (diagnostics)
};

// Forgets the last step's index and choice (at the start of a step).
void reset_wedged(WedgedGrains& w);
// Chooses the grains of the largest-DVDVRR contacts of the `count` blocks with the largest
// (block_sums: the last check's sums of the ContactSet's blocks).
void choose_wedged(const ContactSet& set, const ContactLanes& lanes, const SolverVelocities& vel,
                   const std::vector<CheckSums>& block_sums, int count, WedgedGrains& out);
// The block solve of every chosen grain, in the order chosen, on the impulses in `lanes`
// and the velocities `vel`.
void solve_wedged(WedgedGrains& wedged, ContactLanes& lanes, SolverVelocities& vel);

}  // namespace granflow

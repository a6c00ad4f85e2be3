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
// colouring.hpp) whose largest DVDVRR is among the `count` largest give their contact k of
// largest DVDVRR (CheckSums::max_dvdvrr_contact). Its block (block_solve.hpp) is, when the
// partner j of k is immobile (a glued grain or a wall: 1/m = 0), grain i's contacts with
// immobile partners; when j is a free grain, grains i and j, contact k and both grains'
// contacts with immobile partners. It is chosen if it has two to kMaxBlockContacts
// contacts and shares no grain with a block chosen before it. Before the next sweep each
// chosen block is solved, the impulses of its other contacts frozen, and its impulses and
// velocities written back where the solve takes. Once per check, not after every sweep: on
// the reference case both cut the same sweeps, at 1.22× and 1.09× the time per step; and not
// in place of the sweep's solves of those contacts (a block Gauss–Seidel sweep): that took
// 107.0 sweeps per step against 97.6 (docs/performance.md). The check is still on full
// sweeps and the loop stops only after one, so the verdict and the result are those of a
// nonlinear Gauss–Seidel loop, whose fixed points the block solve keeps.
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

// A chosen block: one grain, or the two grains of a contact (wedged_grains.hpp).
struct WedgedBlock {
  std::uint32_t grain[kMaxBlockGrains] = {};  // indices into SolverVelocities
  std::uint32_t grains = 0;
  std::uint32_t first = 0, count = 0;  // its contacts: WedgedGrains::contacts[first, first + count)
};

struct WedgedGrains {
  // the blocks' contacts with an immobile partner as (grain << 32 | contact), sorted: each
  // grain's run is its contacts with immobile partners, in contact order (not lane order,
  // which depends on the packing width); built at the step's first choice
  std::vector<std::uint64_t> immobile;
  bool indexed = false;
  std::vector<WedgedBlock> chosen;
  std::vector<std::uint32_t> contacts;  // the chosen blocks' contacts (indices into ContactSet::hot)
  std::vector<std::pair<double, std::uint32_t>> top;  // scratch of the choice: (DVDVRR, contact)
  // over the run: block solves tried, taken, and their Newton iterations (what the tests
  // read to know that block solves took part)
  std::uint64_t solves = 0, taken = 0, newton = 0;
};

// Forgets the last step's index and choice (at the start of a step).
void reset_wedged(WedgedGrains& w);
// Chooses the blocks of the largest-DVDVRR contacts of the `count` blocks of the ContactSet
// with the largest (block_sums: the last check's sums of those blocks).
void choose_wedged(const ContactSet& set, const ContactLanes& lanes, const SolverVelocities& vel,
                   const std::vector<CheckSums>& block_sums, int count, WedgedGrains& out);
// The block solve of every chosen block, in the order chosen, on the impulses in `lanes`
// and the velocities `vel` (`set`: the contacts' geometry).
void solve_wedged(WedgedGrains& wedged, const ContactSet& set, ContactLanes& lanes, SolverVelocities& vel);

}  // namespace granflow

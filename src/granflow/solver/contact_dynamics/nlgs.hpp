#pragma once
// The nonlinear Gauss–Seidel loop over the contacts (Jean 1999; LMGC90 nlgs): warm start,
// sweeps of exact local solves (local_solve.hpp) colour by colour, a convergence check
// every check_every sweeps with LMGC90's norms (convergence_norms.hpp), and a sweep cap.
//
// Threads: the groups (colours, or the slab groups of slab_order.hpp) are swept one after
// the other; inside a group the blocks, which share no mobile grain, are shared out among
// the threads, and the serial group runs on one thread. Check sums are kept per block and
// added in block order, so the iterates, the norms and the sweep count are the same bit
// for bit on any thread count. The group sequence is reshuffled every sweep from (seed,
// step, sweep) for the RandomColours order (cd_settings.hpp), fixed otherwise. Relaxation
// ω > 1 backs off within the step while the norm grows between checks.
#include <cstddef>
#include <cstdint>

#include "granflow/core/simd_level.hpp"
#include "granflow/solver/contact_dynamics/cd_settings.hpp"
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"
#include "granflow/solver/contact_dynamics/contact_set.hpp"
#include "granflow/solver/contact_dynamics/convergence_norms.hpp"
#include "granflow/solver/contact_dynamics/focus_sweeps.hpp"

namespace granflow {

struct NlgsResult {
  int iterations = 0;      // sweeps done
  bool converged = false;  // false: the cap was hit
  CheckNorms norms;        // of the last check
};

// Threads of a sweep over `contacts` contacts: one below 1 024; else s.threads if set; else
// up to omp_get_max_threads(), one per 5 000 (slabs) or 12 000 (colours) contacts.
int sweep_threads(std::size_t contacts, const ContactDynamicsSettings& s);
// Adds M^-1 H r of the contacts' (warm-start) impulses to the velocities.
void apply_impulses(const ContactSet& set, SolverVelocities& vel);
// Solves the contact problem. The blocks are swept as `lanes` (pack_lanes of `set`, at the
// vector level `level`: any level gives the same bits), the serial group contact by contact
// in `set`; lanes, set's serial group and vel hold the impulses and velocities v^{n+1} after.
// The blocks' impulses in set.hot stay those before the sweeps until unpack_impulses.
// With s.focus_fraction > 0, the focus sweeps (focus_sweeps.hpp) follow each checking sweep
// from the first check on; `focus` is their scratch.
NlgsResult run_nlgs(ContactSet& set, ContactLanes& lanes, SolverVelocities& vel, const ContactDynamicsSettings& s,
                    std::uint64_t step_seed, SimdLevel level, FocusSet& focus);

}  // namespace granflow

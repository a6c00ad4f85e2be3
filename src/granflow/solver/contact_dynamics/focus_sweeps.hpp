#pragma once
// Extra Gauss–Seidel sweeps over the few contacts that hold the error ("focus sweeps").
//
// Why: on most slow steps of the benchmark's shear cell, 96–99.8 % of ΣDVDVRR (behind
// QuadDVR, the norm that decides) sits in the ten largest contacts (docs/performance.md, "Where the slow
// steps' error sits"). They are a short chain of heavily loaded contacts, wedged between
// a bump of the moving bottom and a sidewall: each sweep moves its impulses a little, and
// the rest of the packing waits for them. A sweep over all contacts costs the same for
// every contact; sweeping those few again between two full sweeps costs a few per cent.
//
// What: at every check that does not stop, up to K = focus_fraction × contacts contacts
// with the largest DVDVRR of that checking sweep are chosen, by binary exponent: every
// contact whose DVDVRR has an exponent of at least e*, the smallest e* for which they are
// no more than K (if the top exponent alone has more than K, its first K in contact order).
// Whole exponent classes keep the choice a counting pass and a marking pass over the lanes,
// then the marks taken in contact order, with no sort; the class that would overflow K is
// left out whole, so fewer than K may be chosen (as few as the top class). Right after
// that check (so once every check_every sweeps), unless it is the last sweep a step may
// take, the chosen contacts are solved M more times in contact order by the projected step
// of local_solve.hpp at their own relaxation ω_f, on the same velocities, so the fixed
// points are those of the plain sweep. (After every full sweep instead, with the choice of
// the last check, was tried on 2026-12-24 and lengthens the tail: docs/performance.md,
// "Focus sweeps vectorised, and their choice without branches".) The check is still on full
// sweeps, and the loop stops only after one (converged or at the cap), so the verdict and
// the result are those of a nonlinear Gauss–Seidel loop.
//
// The chosen contacts are packed into batches of their own by the schedule of
// contact_lanes.hpp (a contact goes to the first group after every group holding an
// earlier chosen contact of its grains), at the first focus sweep after a choice. So a
// focus sweep is the vectorised sweep of lane_solve.hpp over those batches, and gives bit
// for bit the contact-by-contact sweep in contact order. Solved one contact at a time
// (until 2026-12-24), focus sweeps at 8 % made the reference case's run 8.7–10.5 % slower
// while saving 14 % of its sweeps; vectorised, and with the branch-free choice of
// focus_sweeps.cpp, the run takes the time of plain sweeps (docs/performance.md, "Focus
// sweeps vectorised, and their choice without branches").
//
// Determinism: the choice depends on the check's values and the contact order only, and
// the focus sweeps run on one thread, so the iterates are the same on any thread count, at
// any vector level and at either packing width (the residuals are the same bits at all of
// them, lane_solve.hpp; the contact order is the ContactSet's, not the lanes').
#include <cstdint>
#include <vector>

#include "granflow/core/simd_level.hpp"
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"
#include "granflow/solver/contact_dynamics/contact_set.hpp"

namespace granflow {

constexpr unsigned kClasses = 2049;  // of the focus choice: a zero residual, then 2 048 exponents

struct FocusSet {
  std::vector<std::uint32_t> lanes;  // chosen lanes as batch * 8 + lane, in contact order
  // their contacts as they were at the choice, in contact order (chosen.hot), one block of
  // its own for pack_lanes; and that block packed into batches, at the first focus sweep
  // after each choice
  ContactSet chosen;
  ContactLanes packed;
  bool is_packed = false;
  // scratch of the choice: contacts per class of DVDVRR, 1 + its biased binary exponent
  // (2048: inf and NaN; 0: a zero residual or a lane without a contact)
  std::vector<std::uint32_t> per_class = std::vector<std::uint32_t>(kClasses);
  std::vector<std::uint64_t> marked;  // scratch of the choice: bit c for contact c of a chosen class
};

// Chooses at most k contacts of `lanes`' blocks with residual > 0 (or NaN) by exponent, as above.
// Each active lane's `contact` is its contact's index, and `slot` the inverse (pack_lanes).
void choose_focus(const ContactLanes& lanes, std::size_t k, FocusSet& out);
// Solves the chosen contacts `sweeps` times over, in order, with relaxation ω = relax, at
// vector level `level` and the width of `lanes`, starting from the impulses in `lanes`, and
// writes their impulses back into their lanes.
void sweep_focus(SimdLevel level, FocusSet& focus, ContactLanes& lanes, SolverVelocities& vel, int sweeps,
                 double relax);

}  // namespace granflow

#pragma once
// Settings of the contact dynamics solver (SPEC.md §4; Moreau–Jean time stepping with a
// nonlinear Gauss–Seidel loop, as in LMGC90). Plain data with defaults: the run loop fills
// it from the config and calls validate() once before any step.
#include <cstdint>

namespace granflow {

// Which of LMGC90's convergence norms decides (docs/contact_dynamics.md, "Convergence"):
// Quad uses the quadratic means over the contacts, Maxm the largest contact value.
enum class CdNorm { Quad, Maxm };

// The order of the local solves in a sweep (docs/contact_dynamics.md, "Sweep order"):
// RandomColours: greedy colouring of a shuffled contact list, colours in a shuffled order
//   every sweep (colouring.hpp);
// Colours: the same colouring of the list order, colours always in the same order;
// Slabs: x-slabs in two groups of independent blocks, contacts by height inside a slab
//   (slab_order.hpp): two parallel groups per sweep instead of one per colour.
enum class CdOrder { RandomColours, Colours, Slabs };

// The settings of the nonlinear Gauss–Seidel loop (nlgs.hpp): what a step's solve and its
// shadow (below) may set apart, written once for both.
struct CdLoopSettings {
  double tolerance = 1.666e-4;   // LMGC90's default nlgs tolerance
  CdNorm norm = CdNorm::Quad;
  int check_every = 5;           // sweeps between two convergence checks (>= 1)
  int max_iterations = 2000;     // sweep cap; a step reaching it is counted, never silent
  double relaxation = 1.0;       // ω of the projected SOR step (local_solve.hpp), in (0, 2)
  double focus_fraction = 0.0;   // K/contacts of the focus sweeps (focus_sweeps.hpp), in [0, 1]; 0: none
  int focus_sweeps = 2;          // M: extra solves of the K contacts after each full sweep (>= 1)
  double focus_relaxation = 1.8; // ω of the focus sweeps, in (0, 2)
};

// A second solve of every step's contact problem with other loop settings: same contacts,
// same warm start, same velocities, on copies; its sweep count, norm, verdict and time
// are recorded beside the step's (solver.csv) and its result is dropped, so the run is
// the one it would be without it. Setting B is then scored on setting A's problems and
// warm starts (the run's), which is not the same as a run with B. Why: the run is chaotic, so two runs with different loop
// settings soon solve different problems, and their sweep statistics differ by more than
// the settings do (docs/performance.md, "Paired comparisons"); a shadow compares both
// settings on the same problems, step by step. Only what the loop reads can differ (the
// sweep order and the colouring are those of the step). Costs a second solve per step.
// The loop settings are the base (a config without the table sets them like the run's,
// io/config.cpp).
struct ShadowSolve : CdLoopSettings {
  bool enabled = false;
};

// The loop settings are the base, so that the loop reads s.relaxation, s.check_every… of
// either struct.
struct ContactDynamicsSettings : CdLoopSettings {
  double theta = 0.5;            // θ of x^{n+1} = x^n + dt((1-θ) v^n + θ v^{n+1}), in (0, 1]
  double dt = 1.0e-3;            // time step, sqrt(<d>/g)
  CdOrder order = CdOrder::RandomColours;
  std::uint64_t seed = 12345;    // of the RandomColours shuffle: (seed, step, sweep) fix the order
  double alert_distance = 0.05;  // candidate contacts: gap below this, <d> (< World::skin)
  double max_penetration = 0.1;  // blow-up guard on the interpenetration, <d>
  int threads = 0;               // OpenMP threads of the sweep; 0: up to omp_get_max_threads(), one per
                                 // 5 000 (slabs) or 12 000 (colours) contacts (nlgs.cpp)
  ShadowSolve shadow;            // off by default
};

// s with the shadow's loop settings in place of its own (the settings of the shadow solve).
ContactDynamicsSettings shadow_settings(const ContactDynamicsSettings& s);
// The shadow with every loop setting of s (what an unset key of [contact_dynamics.shadow] takes).
ShadowSolve shadow_like(const ContactDynamicsSettings& s);

// Throws InputError naming the first bad field ("contact_dynamics.<field>", or
// "contact_dynamics.shadow.<field>" for an enabled shadow's).
void validate(const ContactDynamicsSettings& s);

}  // namespace granflow

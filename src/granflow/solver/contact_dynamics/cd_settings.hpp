#pragma once
// Settings of the contact dynamics solver (SPEC.md §4; Moreau–Jean time stepping with a
// nonlinear Gauss–Seidel loop, as in LMGC90). Plain data with defaults: the run loop fills
// it from the config and calls validate() once before any step.
#include <cstdint>

namespace granflow {

// Which of LMGC90's convergence norms decides (docs/contact_dynamics.md, "Convergence"):
// Quad uses the quadratic means over the contacts, Maxm the largest contact value.
enum class CdNorm { Quad, Maxm };

struct ContactDynamicsSettings {
  double theta = 0.5;            // θ of x^{n+1} = x^n + dt((1-θ) v^n + θ v^{n+1}), in (0, 1]
  double dt = 1.0e-3;            // time step, sqrt(<d>/g)
  double tolerance = 1.666e-4;   // LMGC90's default nlgs tolerance
  CdNorm norm = CdNorm::Quad;
  int check_every = 5;           // sweeps between two convergence checks (>= 1)
  int max_iterations = 2000;     // sweep cap; a step reaching it is counted, never silent
  double relaxation = 1.0;       // r <- ω r_local + (1-ω) r_old, ω in (0, 1]
  bool random_order = true;      // shuffled colouring and colour sequence per sweep
  std::uint64_t seed = 12345;    // of that shuffle; the order depends on (seed, step, sweep) only
  double alert_distance = 0.05;  // candidate contacts: gap below this, <d> (< World::skin)
  double max_penetration = 0.1;  // blow-up guard on the interpenetration, <d>
  int threads = 0;               // OpenMP threads of the sweep; 0: omp_get_max_threads()
};

// Throws InputError naming the first bad field ("contact_dynamics.<field>").
void validate(const ContactDynamicsSettings& s);

}  // namespace granflow

#pragma once
// A dense, flowing chute state at the paper's stiffness, for benchmarks and comparisons.
//
// Settling 15 000 grains at k_n = 5.6e6 from the insertion lattice would take hours, so
// the pile settles at a soft k_n first, then the stiffness is raised in steps of x4, ending
// at the target k_n with dt = t_c / dt_divisor, and the flow then runs at that stiffness
// for relax_time. Each raise leaves the overlaps of the softer packing, up to
// 4x too deep for the new k_n, and 1 000 steps are only 20 collision times: after the
// last raise the bed pops. On the seed's chute (15 194 grains, seed 1) the contacts fell
// from 21 900 to 4 800 within 4 000 steps and to 3 000 by 8 000 (0.11 time units), came
// back to 18 900 by 5 time units, and then stayed at 18 460-18 960 over the next 20 000
// steps. A benchmark timed in the pop measures a state that changes under it
// (docs/performance.md, "The bench state relaxed: the figures on a steady flow").
#include <cstdint>
#include <ostream>

#include "granflow/state/world.hpp"

namespace granflow {

struct DenseChuteRecipe {
  std::size_t n_grains = 15000;
  double lx = 25.0;            // period; 15 000 grains over 25 x 10 is the paper's depth
  double theta_deg = 40.0;
  double kn = 5.6e6;           // final stiffness
  double settle_kn = 1.0e5;    // stiffness while the pile falls from the lattice (softer lets impacts overlap too much)
  double settle_time = 20.0;   // the top of a 15 000-grain lattice falls ~120 <d>: ~15 time units
  int steps_per_stiffening = 1000;
  double relax_time = 5.0;     // sqrt(<d>/g) at the final k_n after the last raise: the pop is over (above)
  int dt_divisor = 50;
  std::uint64_t seed = 1;
};

World make_dense_chute_state(const DenseChuteRecipe& recipe, std::ostream& log);

}  // namespace granflow

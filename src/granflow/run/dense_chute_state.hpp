#pragma once
// A dense, flowing chute state at the paper's stiffness, for benchmarks and comparisons.
//
// Settling 15 000 grains at k_n = 5.6e6 from the insertion lattice would take hours, so
// the pile settles at a soft k_n first, then the stiffness is raised in steps of x4 (each
// step releases at most a few times the stored elastic energy, F^2/(2 k_n) per contact,
// which the dashpots absorb in a few hundred collision times), ending at the target k_n
// with dt = t_c / dt_divisor.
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
  int dt_divisor = 50;
  std::uint64_t seed = 1;
};

World make_dense_chute_state(const DenseChuteRecipe& recipe, std::ostream& log);

}  // namespace granflow

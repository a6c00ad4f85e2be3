#pragma once
// The dashpot coefficient gamma_n of each Verlet-list entry's pair, kept beside the list
// (solver/soft_sphere/pair_damping.hpp computes it). Valid for the list build, the masses
// and the law it was computed for: masses and glued flags do not change between two builds
// (a scene that changed them in place would have to rebuild the list).
#include <cstdint>
#include <vector>

namespace granflow {

struct PairDamping {
  std::vector<double> gamma_n;                   // [Verlet-list entry], m sqrt(g/<d>)
  std::uint64_t list_build = ~std::uint64_t{0};  // VerletList::builds it was computed for
  double kn = 0;                                 // the dashpot it was computed with
  double damping_factor = 0;
};

}  // namespace granflow

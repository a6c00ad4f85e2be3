#include "granflow/solver/soft_sphere/pair_batch.hpp"

namespace granflow {

// Three clones, chosen once at load time by the CPU: AVX-512 (8 lanes, mask registers for
// the selects), AVX2 (4 lanes), else the x86-64 baseline (SSE2, 2 lanes). None contracts
// to FMA, so all round every operation alike (see pair_batch.hpp).
// tests/solver/test_pair_batch.cpp compiles the loop for each of the three and runs those
// the test machine's CPU has.
[[gnu::target_clones("avx512f", "avx2", "default")]] void apply_contact_law(PairBatch& b, const ContactModel& law,
                                                                             double dt) {
  contact_law_lanes(b, law, dt);
}

}  // namespace granflow

#pragma once
// The overlap check of the pair loop, and the gather of the contacts it finds.
//
// Entry e of list row i touches when |d|² < (r_i + r_j)², d = x_i - x_j. Each touching
// entry gets the next slot of the batch (pair_batch.hpp), in list order, with everything
// the contact law reads: d, |d|², the radii, v_i - v_j, ω_i, ω_j, 1/m_i + 1/m_j, its
// spring, and i, j, e (e the Verlet-list entry, where the spring is). Every entry out of
// contact has its spring zeroed (a broken contact forgets its history).
//
// A chunk is at most kCheckChunk consecutive entries of one row. The two versions decide
// alike for every entry and compute every slot value with the same operations (the same
// subtractions, |d|² = (dx dx + dy dy) + dz dz, no FMA, a NaN distance counted as
// touching), so the batch, hence every force, is bit-identical:
// - scalar: entry by entry, a branch per entry;
// - avx512: the chunk's 8 entries at once: masked gathers of x_j and r_j, one compare into
//   a lane mask, the touching lanes' d, |d|², r_j, j and e compressed into the batch, the
//   broken springs zeroed one by one (there are few).
// The motion part of each slot (velocities, spins, masses, spring) is then copied entry
// by entry on both levels.
// The caller keeps kCheckChunk slots free before each chunk (the vector version writes 8).
#include <cstddef>
#include <cstdint>

#include "granflow/core/simd_level.hpp"
#include "granflow/core/vec3.hpp"
#include "granflow/solver/soft_sphere/pair_batch.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

inline constexpr std::uint32_t kCheckChunk = 8;

// The list columns the check reads and writes: the near list's (neighbor/near_list.hpp)
// grains and entries, and the Verlet list's springs, indexed by entry.
struct ListColumns {
  const std::uint32_t* neighbor;  // grain j of each near entry
  const std::uint32_t* entry;     // its Verlet-list entry
  Vec3* shear;                    // the Verlet list's springs
};

// Checks near entries [k, k + n) of row i (1 <= n <= kCheckChunk) and gathers the touching ones.
// The avx512 level needs 3 × p.size() < 2³¹ (its gathers use 32-bit indices); pair_rows
// uses the scalar level beyond.
void check_chunk(SimdLevel level, PairBatch& b, const Particles& p, ListColumns list, std::uint32_t i,
                 std::uint32_t k, std::uint32_t n);

}  // namespace granflow

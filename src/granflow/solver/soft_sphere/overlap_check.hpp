#pragma once
// The overlap check of the pair loop, and the gather of the contacts it finds.
//
// Near entry q (neighbor/near_list.hpp), the pair (i, j), touches when |d|² < (r_i + r_j)²,
// d = x_i - x_j. Each touching entry gets the next slot of the batch (pair_batch.hpp), in
// list order, with everything the contact law reads: d, |d|², the radii, v_i - v_j, ω_i,
// ω_j, the pair's dashpot coefficient gamma_n (pair_damping.hpp), its spring, and i, j, q
// (where the spring goes back). An entry out of contact has its spring
// zeroed (a broken contact forgets its history): the entries flagged `touched` are zeroed,
// the others are zero already. Each entry's flag is then set to whether it touches.
//
// A chunk is at most kCheckChunk consecutive near entries, of one row or several. The two
// versions decide alike for every entry and compute every slot value with the same
// operations (the same subtractions, |d|² = (dx dx + dy dy) + dz dz, no FMA, a NaN
// distance counted as touching), so the batch, hence every force, is bit-identical:
// - scalar: entry by entry, a branch per entry;
// - avx512: the chunk's 8 entries at once: x_i, x_j, r_i and r_j loaded as the avx2
//   level loads them, four grains at a time, and joined into 8 lanes (faster than gathers
//   on Zen 5), one compare into a lane mask, the touching lanes' d, |d|², radii, i, j and q compressed
//   into the batch, the flags read and written as 8 bytes, and the springs of the lanes
//   that broke since the last check zeroed one by one (few lanes break in a step).
// - avx2: the same in two halves of four lanes, with the positions and radii loaded
//   (128-bit pairs and scalar halves, no gathers); the touching lanes are moved to the
//   front by permutations looked up from the lane mask (AVX2 has no compress), and a
//   full chunk's flags are read by one vector compare and written from a table.
// The motion part of each slot (velocities, spins, spring, gamma_n) is then copied entry
// by entry on every level.
// The caller keeps kCheckChunk slots free before each chunk (the vector version writes 8).
#include <cstddef>
#include <cstdint>

#include "granflow/core/simd_level.hpp"
#include "granflow/core/vec3.hpp"
#include "granflow/solver/soft_sphere/pair_batch.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

inline constexpr std::uint32_t kCheckChunk = 8;

// The near list's columns the check reads and writes (neighbor/near_list.hpp), all indexed
// by near entry: its pairs and flags, and the copies of its springs and of its pairs'
// dashpot coefficients (pair_damping.hpp) kept beside them.
struct ListColumns {
  const std::uint32_t* first;     // grain i of each near entry
  const std::uint32_t* neighbor;  // grain j of each near entry
  std::uint8_t* touched;          // 1: its spring may be nonzero
  Vec3* shear;                    // its spring
  const double* damping;          // its pair's gamma_n
};

// Checks near entries [k, k + n) (1 <= n <= kCheckChunk) and gathers the touching ones.
void check_chunk(SimdLevel level, PairBatch& b, const Particles& p, ListColumns list, std::uint32_t k,
                 std::uint32_t n);

}  // namespace granflow

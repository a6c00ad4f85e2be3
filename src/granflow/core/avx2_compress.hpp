#pragma once
// The kept lanes of four uint32 lanes moved to the front of `slots`, under AVX2, which has
// no compress instruction: one in-register byte shuffle looked up from the 4-bit lane mask,
// then a full 16-byte store (the caller keeps four slots free; the unkept slots take
// anything). Used where a vector test keeps some of four indices: the overlap check's
// touching entries, the row finder's kept neighbours.
#include <cstdint>

#include <immintrin.h>

namespace granflow {

// _mm_shuffle_epi8 bytes for each mask of four lanes.
struct CompressTables {
  std::uint8_t indices[16][16];
};

constexpr CompressTables make_compress_tables() {
  CompressTables t{};
  for (unsigned mask = 0; mask < 16; ++mask) {
    int out = 0;
    for (int lane = 0; lane < 4; ++lane) {
      if (((mask >> lane) & 1u) == 0) continue;
      for (int b = 0; b < 4; ++b) t.indices[mask][4 * out + b] = static_cast<std::uint8_t>(4 * lane + b);
      ++out;
    }
    for (int rest = out; rest < 4; ++rest)
      for (int b = 0; b < 4; ++b) t.indices[mask][4 * rest + b] = static_cast<std::uint8_t>(b);
  }
  return t;
}

inline constexpr CompressTables kCompress = make_compress_tables();

[[gnu::target("avx2")]] inline void put4(std::uint32_t* slots, unsigned keep, __m128i v) {
  const __m128i shuffle = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kCompress.indices[keep]));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(slots), _mm_shuffle_epi8(v, shuffle));
}

}  // namespace granflow

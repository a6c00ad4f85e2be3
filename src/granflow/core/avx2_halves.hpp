#pragma once
// Two 128-bit loads into the two halves of one 256-bit register: [lo₀ lo₁ | hi₀ hi₁].
//
// The AVX2 kernels (the overlap check, the contact-dynamics lane sweep) turn records into
// field vectors with it and in-half unpacks, instead of shuffles across the halves
// (vperm2f128, vpermd), which AMD's Zen 1 runs as several µops at one per 3–4 cycles
// (docs/performance.md). The loads are unaligned: as fast as aligned ones on aligned data,
// so one function serves 64-byte records and packed Vec3 arrays alike.
#include <immintrin.h>

namespace granflow {

[[gnu::target("avx2")]] inline __m256d load_halves(const double* lo, const double* hi) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lo)), _mm_loadu_pd(hi), 1);
}

}  // namespace granflow

#pragma once
// Which vector instructions a kernel may use, chosen once from the CPU (and overridable, so
// a test or `granflow bench --simd scalar` can run the portable path on the same machine).
// Every level gives bit-identical results: the kernels do the same operations in the same
// order on each lane, and nothing is contracted to FMA (-ffp-contract=off).
#include <initializer_list>

namespace granflow {

enum class SimdLevel {
  scalar,  // plain C++, any x86-64
  avx2,    // AVX2 (and POPCNT): 4 double lanes
  avx512,  // AVX-512 F + VL with BMI2 (and POPCNT, which every AVX-512 CPU has): 8 double lanes
};

// Whether this CPU runs the level's kernels.
inline bool cpu_runs(SimdLevel level) {
  __builtin_cpu_init();
  switch (level) {
    case SimdLevel::scalar: return true;
    case SimdLevel::avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
    case SimdLevel::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("bmi2");
  }
  return false;
}

// The best level this CPU runs.
inline SimdLevel detect_simd_level() {
  for (const SimdLevel l : {SimdLevel::avx512, SimdLevel::avx2})
    if (cpu_runs(l)) return l;
  return SimdLevel::scalar;
}

inline const char* simd_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::avx512: return "avx512";
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::scalar: break;
  }
  return "scalar";
}

// The vector levels, for tests that compare each one the CPU runs with the scalar code.
constexpr SimdLevel kVectorLevels[] = {SimdLevel::avx2, SimdLevel::avx512};

}  // namespace granflow

#pragma once
// Which vector instructions a kernel may use, chosen once from the CPU (and overridable, so
// a test or `granflow bench --simd scalar` can run the portable path on the same machine).
// Every level gives bit-identical results: the kernels do the same operations in the same
// order on each lane, and nothing is contracted to FMA (-ffp-contract=off).
namespace granflow {

enum class SimdLevel {
  scalar,  // plain C++, any x86-64
  avx512,  // AVX-512 F + VL with BMI2 (and POPCNT, which every AVX-512 CPU has): 8 double lanes
};

// The best level this CPU runs.
inline SimdLevel detect_simd_level() {
  __builtin_cpu_init();
  const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                      __builtin_cpu_supports("bmi2");
  return avx512 ? SimdLevel::avx512 : SimdLevel::scalar;
}

}  // namespace granflow

#pragma once

// What the CPU can do beyond the baseline the project is built for, asked once.

namespace cyclops {

inline bool CpuHasAvx2() {
#if defined(__x86_64__)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace cyclops

// On a function whose loops the compiler vectorises (at -O3): built once for AVX2 and once for
// the baseline, the CPU's picked when the program loads.
#if defined(__x86_64__)
#define CYCLOPS_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CYCLOPS_VECTOR_CLONES
#endif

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

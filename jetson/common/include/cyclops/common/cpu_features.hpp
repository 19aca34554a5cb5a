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

// AVX-512 with the byte, word and double-word instructions and 256-bit forms (Skylake-SP and
// later Xeons, Ice Lake, Zen 4), with the OS saving its registers.
inline bool CpuHasAvx512() {
#if defined(__x86_64__)
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  return has;
#else
  return false;
#endif
}

// AVX-512 with VBMI's byte permutes too (Ice Lake, Sapphire Rapids, Zen 4).
inline bool CpuHasAvx512Vbmi() {
#if defined(__x86_64__)
  static const bool has = CpuHasAvx512() && __builtin_cpu_supports("avx512vbmi");
  return has;
#else
  return false;
#endif
}

// The widest vectors a path may use, narrowest first.
enum class VectorWidth { kNone, kAvx2, kAvx512 };

inline VectorWidth CpuVectorWidth() {
  if (CpuHasAvx512() && CpuHasAvx2()) {
    return VectorWidth::kAvx512;
  }
  return CpuHasAvx2() ? VectorWidth::kAvx2 : VectorWidth::kNone;
}

// `wanted`, or as wide as the CPU goes if that is narrower.
inline VectorWidth AtMostCpus(VectorWidth wanted) {
  return static_cast<int>(wanted) < static_cast<int>(CpuVectorWidth()) ? wanted : CpuVectorWidth();
}

// Whether a path asked for `width` runs it here, rather than a narrower one.
inline bool CpuRuns(VectorWidth width) {
  return AtMostCpus(width) == width;
}

inline const char* ToString(VectorWidth width) {
  switch (width) {
    case VectorWidth::kNone:
      return "no vectors";
    case VectorWidth::kAvx2:
      return "AVX2";
    case VectorWidth::kAvx512:
      return "AVX-512";
  }
  return "unknown vectors";
}

}  // namespace cyclops

// On a function written with AVX-512 intrinsics, called only where CpuHasAvx512() (x86 only).
#if defined(__x86_64__)
#define CYCLOPS_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx2")))

// Around such functions. GCC 12's AVX-512 intrinsics start from an undefined vector, which its
// flow analysis then reports as (maybe) used uninitialised, in its own headers; and
// unoptimised, some are macros that pass a 16-bit mask to a builtin taking a signed one.
#if defined(__GNUC__) && !defined(__clang__)
#define CYCLOPS_AVX512_BEGIN                                                                 \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"") \
      _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")                                  \
          _Pragma("GCC diagnostic ignored \"-Wsign-conversion\"")
#define CYCLOPS_AVX512_END _Pragma("GCC diagnostic pop")
#else
#define CYCLOPS_AVX512_BEGIN
#define CYCLOPS_AVX512_END
#endif
#endif

// On a function whose loops the compiler vectorises (at -O3): built for AVX-512 (x86-64-v4: F,
// BW, CD, DQ, VL, in 512-bit vectors), for AVX2 and for the baseline, the CPU's best picked when
// the program loads. Integer loops give the same results in each.
#if defined(__x86_64__)
#define CYCLOPS_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define CYCLOPS_VECTOR_CLONES
#endif

#pragma once

// For x86-64 kernel files (*_x86.cpp) only: what the CPU has, and the attributes that build a
// function for it. The rest of the build asks cpu_features.hpp, which names widths.

#include "cyclops/common/cpu_features.hpp"

namespace cyclops {

bool CpuHasAvx2();
// AVX-512 with the byte, word and double-word instructions and 256-bit forms (Skylake-SP and
// later Xeons, Ice Lake, Zen 4), with the OS saving its registers.
bool CpuHasAvx512();
// AVX-512 with VBMI's byte permutes too (Ice Lake, Sapphire Rapids, Zen 4).
bool CpuHasAvx512Vbmi();

// An operation's x86 table for `width`: its AVX-512 one where the CPU runs 512-bit vectors, the
// width allows them and there is one (null: none of its own), else its AVX2 one where the CPU
// runs 256-bit vectors; null for the portable kernels.
template <typename Kernels>
const Kernels* X86Kernels(VectorWidth width, const Kernels* avx512, const Kernels* avx2) {
  switch (AtMostCpus(width)) {
    case VectorWidth::k512:
      return avx512 != nullptr ? avx512 : avx2;
    case VectorWidth::k256:
      return avx2;
    case VectorWidth::k128:
    case VectorWidth::kNone:
      break;
  }
  return nullptr;
}

}  // namespace cyclops

// The project builds for baseline x86-64: a kernel for more is built so by its attribute, and
// called only where the CPU has it (CpuRuns).
#define CYCLOPS_AVX2 __attribute__((target("avx2")))
#define CYCLOPS_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx2")))

// Around AVX-512 kernels. GCC 12's AVX-512 intrinsics start from an undefined vector, which its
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

// The row sums' x86-64 kernel: sixteen at a time with AVX2 (AVX-512 would carry across four
// 128-bit blocks instead of two, for rows of a few hundred pixels).

#include <immintrin.h>

#include "cyclops/common/simd_x86.hpp"
#include "row_scan.hpp"

namespace cyclops::perception::row_scan {
namespace {

// The running sums of sixteen 16-bit lanes, not counting what came before them.
CYCLOPS_AVX2 __attribute__((always_inline)) inline __m256i SumWithin(__m256i x) {
  x = _mm256_add_epi16(x, _mm256_slli_si256(x, 2));
  x = _mm256_add_epi16(x, _mm256_slli_si256(x, 4));
  x = _mm256_add_epi16(x, _mm256_slli_si256(x, 8));
  // The shifts stay within 128-bit halves: the upper half still needs the lower one's total.
  const __m256i last_word = _mm256_set1_epi16(0x0F0E);
  const __m256i lower_total = _mm256_shuffle_epi8(_mm256_permute2x128_si256(x, x, 0x08), last_word);
  return _mm256_add_epi16(x, lower_total);
}

// Lane 15 in every lane.
CYCLOPS_AVX2 __attribute__((always_inline)) inline __m256i LastInAll(__m256i x) {
  const __m256i last = _mm256_shuffle_epi8(x, _mm256_set1_epi16(0x0F0E));
  return _mm256_permute2x128_si256(last, last, 0x11);
}

CYCLOPS_AVX2 std::size_t RunningSumsAvx2(const std::uint8_t* in, std::size_t n,
                                         std::uint16_t* out) {
  __m256i carry = _mm256_setzero_si256();
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m256i x = _mm256_cvtepu8_epi16(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i)));  // NOLINT: unaligned load
    const __m256i sums = _mm256_add_epi16(SumWithin(x), carry);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), sums);  // NOLINT: unaligned store
    carry = LastInAll(sums);
  }
  return i;
}

constexpr Kernels kAvx2{&RunningSumsAvx2};

}  // namespace

const Kernels* VectorKernels(VectorWidth width) {
  return X86Kernels<Kernels>(width, nullptr, &kAvx2);
}

}  // namespace cyclops::perception::row_scan

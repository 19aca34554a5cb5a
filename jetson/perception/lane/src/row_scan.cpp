#include "row_scan.hpp"

#include <bit>
#include <cstring>

#include "cyclops/common/cpu_features.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace cyclops::perception {
namespace {

void RunningSumsOneByOne(const std::uint8_t* in, std::size_t n, std::uint16_t sum,
                         std::uint16_t* out) {
  for (std::size_t i = 0; i < n; ++i) {
    sum = static_cast<std::uint16_t>(sum + in[i]);
    out[i] = sum;
  }
}

#if defined(__x86_64__)
// The running sums of sixteen 16-bit lanes, not counting what came before them.
__attribute__((target("avx2"), always_inline)) inline __m256i SumWithin(__m256i x) {
  x = _mm256_add_epi16(x, _mm256_slli_si256(x, 2));
  x = _mm256_add_epi16(x, _mm256_slli_si256(x, 4));
  x = _mm256_add_epi16(x, _mm256_slli_si256(x, 8));
  // The shifts stay within 128-bit halves: the upper half still needs the lower one's total.
  const __m256i last_word = _mm256_set1_epi16(0x0F0E);
  const __m256i lower_total = _mm256_shuffle_epi8(_mm256_permute2x128_si256(x, x, 0x08), last_word);
  return _mm256_add_epi16(x, lower_total);
}

// Lane 15 in every lane.
__attribute__((target("avx2"), always_inline)) inline __m256i LastInAll(__m256i x) {
  const __m256i last = _mm256_shuffle_epi8(x, _mm256_set1_epi16(0x0F0E));
  return _mm256_permute2x128_si256(last, last, 0x11);
}

__attribute__((target("avx2"))) std::size_t RunningSumsAvx2(const std::uint8_t* in, std::size_t n,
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

#endif

}  // namespace

void RunningSums(const std::uint8_t* in, std::size_t n, std::uint16_t* out) {
  std::size_t done = 0;
#if defined(__x86_64__)
  if (CpuHasAvx2()) {
    done = RunningSumsAvx2(in, n, out);
  }
#endif
  RunningSumsOneByOne(in + done, n - done, done == 0 ? std::uint16_t{0} : out[done - 1],
                      out + done);
}

SpanSums SumSpan(const std::uint8_t* bits, int lo, int hi) {
  std::int32_t count = 0;
  std::int32_t columns = 0;
  int u = lo;
  // Eight 0/1 bytes at a time in one 64-bit word: a multiply by bytes 1 1 ... 1 sums them into
  // its top byte, one by 7 6 ... 0 (from the top) their offsets; no sum reaches 256, so no byte
  // carries into the next.
  constexpr std::uint64_t kOnes = 0x0101010101010101;
  constexpr std::uint64_t kOffsets = 0x0001020304050607;
  static_assert(std::endian::native == std::endian::little, "byte u + i is the word's byte i");
  for (; u + 8 <= hi; u += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, bits + u, sizeof word);
    const auto n = static_cast<std::int32_t>((word * kOnes) >> 56U);
    count += n;
    columns += n * u + static_cast<std::int32_t>((word * kOffsets) >> 56U);
  }
  for (; u < hi; ++u) {
    count += bits[u];
    columns += bits[u] * u;
  }
  return {count, columns};
}

CYCLOPS_VECTOR_CLONES void AddToCounts(const std::uint8_t* bits, std::size_t n,
                                       std::int32_t* counts) {
  for (std::size_t u = 0; u < n; ++u) {
    counts[u] += bits[u];
  }
}

}  // namespace cyclops::perception

#include "row_scan.hpp"

#include "cyclops/common/cpu_features.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace cyclops::perception {
namespace {

// Sixteen 16-bit columns: the vector path's sums stay exact while the column sum does, which
// holds for rows up to this wide (361 * 362 / 2 < 65536).
constexpr std::size_t kMaxExactColumnsRow = 362;

void RunningSumsOneByOne(const std::uint8_t* in, std::size_t n, std::uint16_t sum,
                         std::uint16_t* out) {
  for (std::size_t i = 0; i < n; ++i) {
    sum = static_cast<std::uint16_t>(sum + in[i]);
    out[i] = sum;
  }
}

void CountsAndColumnsOneByOne(const std::uint8_t* bits, std::size_t first, std::size_t n,
                              std::int32_t* count, std::int32_t* column) {
  std::int32_t count_sum = first == 0 ? 0 : count[first];
  std::int32_t column_sum = first == 0 ? 0 : column[first];
  for (std::size_t u = first; u < n; ++u) {
    count_sum += bits[u];
    column_sum += bits[u] * static_cast<std::int32_t>(u);
    count[u + 1] = count_sum;
    column[u + 1] = column_sum;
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

// Sixteen 16-bit lanes widened to 32 bits.
__attribute__((target("avx2"), always_inline)) inline void StoreWide(std::int32_t* at,
                                                                     __m256i words) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(at),  // NOLINT: unaligned store
                      _mm256_cvtepu16_epi32(_mm256_castsi256_si128(words)));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(at + 8),  // NOLINT: unaligned store
                      _mm256_cvtepu16_epi32(_mm256_extracti128_si256(words, 1)));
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

__attribute__((target("avx2"))) std::size_t CountsAndColumnsAvx2(const std::uint8_t* bits,
                                                                 std::size_t n, std::int32_t* count,
                                                                 std::int32_t* column) {
  __m256i count_carry = _mm256_setzero_si256();
  __m256i column_carry = _mm256_setzero_si256();
  __m256i columns = _mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m256i sixteen = _mm256_set1_epi16(16);
  std::size_t u = 0;
  for (; u + 16 <= n; u += 16) {
    const __m256i b = _mm256_cvtepu8_epi16(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(bits + u)));  // NOLINT: unaligned load
    const __m256i counts = _mm256_add_epi16(SumWithin(b), count_carry);
    const __m256i sums = _mm256_add_epi16(SumWithin(_mm256_mullo_epi16(b, columns)), column_carry);
    StoreWide(count + u + 1, counts);
    StoreWide(column + u + 1, sums);
    count_carry = LastInAll(counts);
    column_carry = LastInAll(sums);
    columns = _mm256_add_epi16(columns, sixteen);
  }
  return u;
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

void RunningCountsAndColumns(const std::uint8_t* bits, std::size_t n, std::int32_t* count,
                             std::int32_t* column) {
  std::size_t done = 0;
  count[0] = 0;
  column[0] = 0;
#if defined(__x86_64__)
  if (CpuHasAvx2() && n <= kMaxExactColumnsRow) {
    done = CountsAndColumnsAvx2(bits, n, count, column);
  }
#endif
  CountsAndColumnsOneByOne(bits, done, n, count, column);
}

}  // namespace cyclops::perception

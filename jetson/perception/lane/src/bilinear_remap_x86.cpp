// BilinearRemap's x86-64 kernels: eight pixels at a time with AVX2 (two gathers), sixteen with
// AVX-512, and where the CPU has AVX-512 VBMI, a window's sixteen with three loads and two byte
// permutes instead of two gathers.

#include <immintrin.h>

#include <cstring>

#include "bilinear_remap_kernels.hpp"
#include "cyclops/common/simd_x86.hpp"

namespace cyclops::perception::remap {
namespace {

// Pixels [first, ...) eight at a time: returns how many it wrote.
CYCLOPS_AVX2 std::size_t BlendAvx2From(const Run& run, std::uint8_t* view, std::size_t first) {
  const auto* base = reinterpret_cast<const int*>(run.frame);  // NOLINT: byte-addressed gather
  const __m256i row = _mm256_set1_epi32(static_cast<int>(run.frame_width_px));
  // Each lane's first two bytes (a row's two reads) widened to two 16-bit lanes.
  const __m256i pair_bytes =
      _mm256_setr_epi8(0, -1, 1, -1, 4, -1, 5, -1, 8, -1, 9, -1, 12, -1, 13, -1, 0, -1, 1, -1, 4,
                       -1, 5, -1, 8, -1, 9, -1, 12, -1, 13, -1);
  const __m256i half = _mm256_set1_epi32(1 << (kWeightBits - 1));
  const __m128i low_bits = _mm_set1_epi16(kFractions - 1);
  const __m128i whole = _mm_set1_epi16(kFractions);
  std::size_t i = first;
  for (; i + 8 <= run.n; i += 8) {
    const __m256i offset =
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(run.offsets + i));  // NOLINT
    const __m128i frac =
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(run.fracs + i));  // NOLINT
    const __m256i top = _mm256_i32gather_epi32(base, offset, 1);
    const __m256i bottom = _mm256_i32gather_epi32(base, _mm256_add_epi32(offset, row), 1);
    // The weights from the fractions, as 16-bit pairs: (32 - fx, fx) times 32 - fy and fy.
    const __m128i fx = _mm_and_si128(frac, low_bits);
    const __m128i fy = _mm_srli_epi16(frac, kFractionBits);
    const __m128i rest_x = _mm_sub_epi16(whole, fx);
    const __m128i rest_y = _mm_sub_epi16(whole, fy);
    const __m256i x_pairs =
        _mm256_setr_m128i(_mm_unpacklo_epi16(rest_x, fx), _mm_unpackhi_epi16(rest_x, fx));
    const __m256i top_weights = _mm256_mullo_epi16(
        x_pairs,
        _mm256_setr_m128i(_mm_unpacklo_epi16(rest_y, rest_y), _mm_unpackhi_epi16(rest_y, rest_y)));
    const __m256i bottom_weights = _mm256_mullo_epi16(
        x_pairs, _mm256_setr_m128i(_mm_unpacklo_epi16(fy, fy), _mm_unpackhi_epi16(fy, fy)));
    __m256i sum = _mm256_add_epi32(
        _mm256_madd_epi16(_mm256_shuffle_epi8(top, pair_bytes), top_weights),
        _mm256_madd_epi16(_mm256_shuffle_epi8(bottom, pair_bytes), bottom_weights));
    sum = _mm256_srli_epi32(_mm256_add_epi32(sum, half), kWeightBits);
    const __m256i words = _mm256_packus_epi32(sum, sum);
    const __m256i bytes = _mm256_packus_epi16(words, words);
    const auto low = static_cast<std::uint32_t>(_mm256_cvtsi256_si32(bytes));
    const auto high = static_cast<std::uint32_t>(_mm256_extract_epi32(bytes, 4));
    std::memcpy(view + i, &low, sizeof low);
    std::memcpy(view + i + 4, &high, sizeof high);
  }
  return i - first;
}

std::size_t BlendAvx2(const Run& run, std::uint8_t* view) {
  return BlendAvx2From(run, view, 0);
}

CYCLOPS_AVX512_BEGIN

// A value in both 16-bit halves of each lane.
CYCLOPS_AVX512 __attribute__((always_inline)) inline __m512i InBothHalves(__m512i v) {
  return _mm512_or_si512(v, _mm512_slli_epi32(v, 16));
}

// BlendAvx2From's arithmetic for sixteen pixels, from each one's two reads of its top row and
// two of its bottom row as 16-bit pairs: the weights as 16-bit pairs in each 32-bit lane, built
// by shifts instead of unpacking.
CYCLOPS_AVX512 __attribute__((always_inline)) inline void BlendSixteen(__m512i top_pairs,
                                                                       __m512i bottom_pairs,
                                                                       const std::uint16_t* fracs,
                                                                       std::uint8_t* view) {
  const __m512i low_bits = _mm512_set1_epi32(kFractions - 1);
  const __m512i whole = _mm512_set1_epi32(kFractions);
  const __m512i frac = _mm512_cvtepu16_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(fracs)));  // NOLINT: unaligned load
  const __m512i fx = _mm512_and_si512(frac, low_bits);
  const __m512i fy = _mm512_srli_epi32(frac, kFractionBits);
  const __m512i x_pairs = _mm512_or_si512(_mm512_sub_epi32(whole, fx), _mm512_slli_epi32(fx, 16));
  const __m512i top_weights =
      _mm512_mullo_epi16(x_pairs, InBothHalves(_mm512_sub_epi32(whole, fy)));
  const __m512i bottom_weights = _mm512_mullo_epi16(x_pairs, InBothHalves(fy));
  __m512i sum = _mm512_add_epi32(_mm512_madd_epi16(top_pairs, top_weights),
                                 _mm512_madd_epi16(bottom_pairs, bottom_weights));
  sum = _mm512_srli_epi32(_mm512_add_epi32(sum, _mm512_set1_epi32(1 << (kWeightBits - 1))),
                          kWeightBits);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(view),  // NOLINT: unaligned 16 bytes
                   _mm512_cvtusepi32_epi8(sum));
}

// Each lane's first two bytes (a row's two reads) widened to two 16-bit lanes.
CYCLOPS_AVX512 __attribute__((always_inline)) inline __m512i PairBytes(__m512i gathered) {
  return _mm512_shuffle_epi8(
      gathered, _mm512_broadcast_i32x4(
                    _mm_setr_epi8(0, -1, 1, -1, 4, -1, 5, -1, 8, -1, 9, -1, 12, -1, 13, -1)));
}

// Sixteen pixels from their reads gathered: each top-left read at `offsets`, a frame row of
// `row` bytes.
CYCLOPS_AVX512 __attribute__((always_inline)) inline void BlendGathered(const std::uint8_t* frame,
                                                                        const std::int32_t* offsets,
                                                                        __m512i row,
                                                                        const std::uint16_t* fracs,
                                                                        std::uint8_t* view) {
  const __m512i offset = _mm512_loadu_si512(offsets);
  BlendSixteen(PairBytes(_mm512_i32gather_epi32(offset, frame, 1)),
               PairBytes(_mm512_i32gather_epi32(_mm512_add_epi32(offset, row), frame, 1)), fracs,
               view);
}

CYCLOPS_AVX512 std::size_t BlendAvx512(const Run& run, std::uint8_t* view) {
  const __m512i row = _mm512_set1_epi32(static_cast<int>(run.frame_width_px));
  std::size_t i = 0;
  for (; i + 16 <= run.n; i += 16) {
    BlendGathered(run.frame, run.offsets + i, row, run.fracs + i, view + i);
  }
  return i + BlendAvx2From(run, view, i);
}

// BlendAvx512, but where a sixteen's reads lie in a window of its frame, they are three 64-byte
// loads, its rows r, r + 1 and r + 2, and two byte permutes of them instead of two gathers: the
// same bytes.
__attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vbmi,avx2"))) std::size_t
BlendAvx512Windows(const Run& run, std::uint8_t* view) {
  const __m512i row = _mm512_set1_epi32(static_cast<int>(run.frame_width_px));
  const std::ptrdiff_t w = run.frame_width_px;
  // The first and third byte of each lane: a row's two reads, each as a 16-bit lane.
  constexpr __mmask64 kPairBytes = 0x5555555555555555ULL;
  static_assert(kWindowPixels == 16 && kWindowBytes == 64);
  std::size_t i = 0;
  for (std::size_t group = 0; i + 16 <= run.n; i += 16, ++group) {
    const std::int32_t base = run.window_bases[group];
    if (base >= 0) {
      const std::uint8_t* at = run.frame + base;
      const __m512i first = _mm512_loadu_si512(at);
      const __m512i second = _mm512_loadu_si512(at + w);
      const __m512i third = _mm512_loadu_si512(at + 2 * w);
      const __m512i index = _mm512_loadu_si512(run.window_reads + group * kWindowBytes);
      BlendSixteen(_mm512_maskz_permutex2var_epi8(kPairBytes, first, index, second),
                   _mm512_maskz_permutex2var_epi8(kPairBytes, second, index, third), run.fracs + i,
                   view + i);
    } else {
      BlendGathered(run.frame, run.offsets + i, row, run.fracs + i, view + i);
    }
  }
  return i + BlendAvx2From(run, view, i);
}

CYCLOPS_AVX512_END

constexpr Kernels kAvx2{&BlendAvx2, false};
constexpr Kernels kAvx512{&BlendAvx512, false};
constexpr Kernels kAvx512Windows{&BlendAvx512Windows, true};

}  // namespace

const Kernels* VectorKernels(VectorWidth width) {
  return X86Kernels<Kernels>(width, CpuHasAvx512Vbmi() ? &kAvx512Windows : &kAvx512, &kAvx2);
}

}  // namespace cyclops::perception::remap

// The renderer's x86-64 exposure kernels: ExposeOne eight pixels at a time with AVX2 and sixteen
// with AVX-512, operation for operation (this file is built without contracting multiplies and
// adds into FMAs), so the same bits.

#include <immintrin.h>

#include <array>

#include "camera_renderer_kernels.hpp"
#include "cyclops/common/simd_x86.hpp"

namespace cyclops::sim::expose {
namespace {

// ExposeOne for eight pixels, operation for operation: their 8-bit levels, in the low 8 bytes.
CYCLOPS_AVX2 __m128i ExposedEightAvx2(__m256 level, __m256 gain, __m256 noise) {
  __m256 value = _mm256_add_ps(_mm256_mul_ps(level, gain), noise);
  const __m256 outside = _mm256_cmp_ps(level, _mm256_set1_ps(kOutsideLens), _CMP_EQ_OQ);
  value = _mm256_blendv_ps(value, _mm256_setzero_ps(), outside);
  value = _mm256_max_ps(_mm256_min_ps(value, _mm256_set1_ps(255.0f)), _mm256_setzero_ps());
  const __m256i ints = _mm256_cvttps_epi32(_mm256_add_ps(value, _mm256_set1_ps(0.5f)));
  const __m128i words =
      _mm_packus_epi32(_mm256_castsi256_si128(ints), _mm256_extracti128_si256(ints, 1));
  return _mm_packus_epi16(words, words);
}

// Pixels [0, n) of a run, eight at a time: returns how many it exposed (a multiple of 8).
CYCLOPS_AVX2 int ExposeEightsAvx2(const float* level, const float* gain, const NoiseWalk& noise,
                                  std::size_t pixel, int n, std::uint8_t* out) {
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m128i bytes =
        ExposedEightAvx2(_mm256_loadu_ps(level + i), _mm256_loadu_ps(gain + i),
                         _mm256_loadu_ps(noise.At(pixel + static_cast<std::size_t>(i))));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), bytes);  // NOLINT: unaligned 8 bytes
  }
  return i;
}

// The last n < 8 pixels of a run as one eight.
CYCLOPS_AVX2 void ExposeTailAvx2(const float* level, const float* gain, const NoiseWalk& noise,
                                 std::size_t pixel, int n, std::uint8_t* out) {
  // The noise run is readable kNoiseWrap samples past any start (it repeats its first ones).
  const __m256i used =
      _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  alignas(16) std::array<std::uint8_t, 16> bytes{};
  _mm_store_si128(reinterpret_cast<__m128i*>(bytes.data()),  // NOLINT: an aligned store
                  ExposedEightAvx2(_mm256_maskload_ps(level, used), _mm256_maskload_ps(gain, used),
                                   _mm256_loadu_ps(noise.At(pixel))));
  for (int k = 0; k < n; ++k) {
    out[k] = bytes[static_cast<std::size_t>(k)];
  }
}

// The same for n pixels of a row that are not side by side, eight at a time: `column` holds
// theirs, and the noise is each one's own sample. Returns how many it exposed.
CYCLOPS_AVX2 int ExposeScatteredAvx2(const float* level, const float* gain, const NoiseWalk& noise,
                                     std::size_t row_pixel, const std::uint16_t* column, int n,
                                     std::uint8_t* row) {
  const __m256i start =
      _mm256_set1_epi32(static_cast<int>((noise.start + row_pixel) & (kNoiseSamples - 1)));
  const __m256i mask = _mm256_set1_epi32(static_cast<int>(kNoiseSamples - 1));
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256i index = _mm256_and_si256(
        _mm256_add_epi32(start, _mm256_cvtepu16_epi32(_mm_loadu_si128(
                                    reinterpret_cast<const __m128i*>(column + i)))),  // NOLINT
        mask);
    const __m256 noise_dn = _mm256_i32gather_ps(noise.samples, index, 4);
    const __m128i bytes =
        ExposedEightAvx2(_mm256_loadu_ps(level + i), _mm256_loadu_ps(gain + i), noise_dn);
    alignas(16) std::array<std::uint8_t, 16> out{};
    _mm_store_si128(reinterpret_cast<__m128i*>(out.data()), bytes);  // NOLINT: an aligned store
    for (std::size_t k = 0; k < 8; ++k) {
      row[column[static_cast<std::size_t>(i) + k]] = out[k];
    }
  }
  return i;
}

CYCLOPS_AVX512_BEGIN
// ExposeOne for a run, sixteen pixels at a time, operation for operation (this file is built
// without contracting multiplies and adds into FMAs); the last few as a masked sixteen.
CYCLOPS_AVX512 void ExposeRunAvx512(const float* level, const float* gain, const NoiseWalk& noise,
                                    std::size_t pixel, int n, std::uint8_t* out) {
  const __m512 outside = _mm512_set1_ps(kOutsideLens);
  const __m512 top = _mm512_set1_ps(255.0f);
  const __m512 zero = _mm512_setzero_ps();
  const __m512 half = _mm512_set1_ps(0.5f);
  const float* samples = noise.samples;
  const std::size_t start = noise.start;
  for (int i = 0; i < n; i += 16) {
    const auto used = static_cast<__mmask16>(n - i >= 16 ? 0xFFFFu : (1u << (n - i)) - 1u);
    const __m512 l = _mm512_maskz_loadu_ps(used, level + i);
    const __m512 g = _mm512_maskz_loadu_ps(used, gain + i);
    const __m512 e = _mm512_maskz_loadu_ps(
        used, samples + ((start + pixel + static_cast<std::size_t>(i)) & (kNoiseSamples - 1)));
    const __mmask16 seen = _mm512_cmp_ps_mask(l, outside, _CMP_NEQ_UQ);
    const __m512 value = _mm512_maskz_mov_ps(seen, _mm512_add_ps(_mm512_mul_ps(l, g), e));
    const __m512 clipped = _mm512_max_ps(_mm512_min_ps(value, top), zero);
    _mm512_mask_cvtepi32_storeu_epi8(out + i, used,
                                     _mm512_cvttps_epi32(_mm512_add_ps(clipped, half)));
  }
}
CYCLOPS_AVX512_END

// A run: its eights, then its last few as one eight.
CYCLOPS_AVX2 void ExposeRunAvx2(const float* level, const float* gain, const NoiseWalk& noise,
                                std::size_t pixel, int n, std::uint8_t* out) {
  const int i = ExposeEightsAvx2(level, gain, noise, pixel, n, out);
  if (i < n) {
    ExposeTailAvx2(level + i, gain + i, noise, pixel + static_cast<std::size_t>(i), n - i, out + i);
  }
}

constexpr Kernels kAvx2{&ExposeRunAvx2, &ExposeScatteredAvx2};
// Scattered pixels have no AVX-512 kernel: their noise is a gather of eight either way.
constexpr Kernels kAvx512{&ExposeRunAvx512, &ExposeScatteredAvx2};

}  // namespace

const Kernels* VectorKernels(VectorWidth width) {
  return X86Kernels<Kernels>(width, &kAvx512, &kAvx2);
}

}  // namespace cyclops::sim::expose

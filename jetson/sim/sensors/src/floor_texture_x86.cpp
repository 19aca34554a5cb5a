// The floor's x86-64 kernels: SampleRotated eight points at a time with AVX2 and sixteen with
// AVX-512, and Bake's rows eight texels at a time with AVX2. Each is the one-point path's
// arithmetic operation for operation (this file is built without contracting multiplies and
// adds into FMAs), so the same bits.

#include <immintrin.h>

#include <array>
#include <cmath>
#include <limits>

#include "cyclops/common/simd_x86.hpp"
#include "floor_texture_kernels.hpp"

namespace cyclops::sim {

struct FloorTexture::Vectors {
  // Eights the vectors cannot take (off the grid, or a tile not baked yet) and the last few
  // points take the one-point path.
  __attribute__((target("avx2"))) static void SampleRotatedAvx2(
      const FloorTexture& texture, float gx0, float gy0, float c, float s, const float* fx,
      const float* fy, const float* otherwise, int n, float* out);
  // Returns false, having written nothing, where a point needs the one-point path (off the
  // grid, or a tile not baked yet). Fewer `lanes` than eight: only those are read and written.
  __attribute__((target("avx2"), always_inline)) static inline bool SampleEightAvx2(
      const FloorTexture& texture, float gx0, float gy0, float c, float s, const float* fx,
      const float* fy, const float* otherwise, float* out, int lanes = 8);
  __attribute__((target("avx2"))) static std::size_t ShadeRowAvx2(const FloorTexture& texture,
                                                                  const MottleRow& mottle,
                                                                  const MottleColumns& columns,
                                                                  const float* paint,
                                                                  std::uint8_t* out);
  // The same sixteen at a time; sixteens it cannot take go to the AVX2 path.
  CYCLOPS_AVX512 static void SampleRotatedAvx512(const FloorTexture& texture, float gx0, float gy0,
                                                 float c, float s, const float* fx, const float* fy,
                                                 const float* otherwise, int n, float* out);
  CYCLOPS_AVX512 __attribute__((always_inline)) static inline bool SampleSixteenAvx512(
      const FloorTexture& texture, float gx0, float gy0, float c, float s, const float* fx,
      const float* fy, const float* otherwise, float* out, int lanes = 16);
};

namespace {

// The first `lanes` of eight floats, the others NaN; and their store.
__attribute__((target("avx2"), always_inline)) inline __m256 LoadLanes(const float* p, int lanes,
                                                                       __m256i used) {
  if (lanes == 8) {
    return _mm256_loadu_ps(p);
  }
  return _mm256_blendv_ps(_mm256_set1_ps(std::numeric_limits<float>::quiet_NaN()),
                          _mm256_maskload_ps(p, used), _mm256_castsi256_ps(used));
}

__attribute__((target("avx2"), always_inline)) inline void StoreLanes(float* p, __m256 v, int lanes,
                                                                      __m256i used) {
  if (lanes == 8) {
    _mm256_storeu_ps(p, v);
  } else {
    _mm256_maskstore_ps(p, used, v);
  }
}

}  // namespace

// The one-point path's arithmetic, operation for operation, eight lanes at a time: the results
// are the same bits. No FMA: the scalar path rounds every product. Eights the vectors cannot
// take (off the grid, or a tile not baked yet) and the last few points take the one-point path.
__attribute__((target("avx2"))) void FloorTexture::Vectors::SampleRotatedAvx2(
    const FloorTexture& texture, float gx0, float gy0, float c, float s, const float* fx,
    const float* fy, const float* otherwise, int n, float* out) {
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    if (!SampleEightAvx2(texture, gx0, gy0, c, s, fx + i, fy + i, otherwise + i, out + i)) {
      texture.SampleOne(gx0, gy0, c, s, fx + i, fy + i, otherwise + i, 8, out + i);
    }
  }
  if (i == n) {
    return;
  }
  // The last few points as an eight whose other lanes see nothing (NaN), which the vector
  // path masks out: a run's tail costs one eight, not a point at a time.
  if (!SampleEightAvx2(texture, gx0, gy0, c, s, fx + i, fy + i, otherwise + i, out + i, n - i)) {
    texture.SampleOne(gx0, gy0, c, s, fx + i, fy + i, otherwise + i, n - i, out + i);
  }
}

__attribute__((target("avx2"), always_inline)) inline bool FloorTexture::Vectors::SampleEightAvx2(
    const FloorTexture& texture, float gx0, float gy0, float c, float s, const float* fx,
    const float* fy, const float* otherwise, float* out, int lanes) {
  // With fewer lanes, the others are read as NaN (nothing seen) and not written.
  const __m256i used =
      _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  const __m256 x = LoadLanes(fx, lanes, used);
  const __m256 y = LoadLanes(fy, lanes, used);
  const __m256 valid = _mm256_cmp_ps(x, x, _CMP_ORD_Q);
  if (_mm256_movemask_ps(valid) == 0) {
    StoreLanes(out, LoadLanes(otherwise, lanes, used), lanes, used);
    return true;
  }
  const __m256 vc = _mm256_set1_ps(c);
  const __m256 vs = _mm256_set1_ps(s);
  const __m256 gx =
      _mm256_sub_ps(_mm256_add_ps(_mm256_set1_ps(gx0), _mm256_mul_ps(vc, x)), _mm256_mul_ps(vs, y));
  const __m256 gy =
      _mm256_add_ps(_mm256_add_ps(_mm256_set1_ps(gy0), _mm256_mul_ps(vs, x)), _mm256_mul_ps(vc, y));
  const __m256i valid_i = _mm256_castps_si256(valid);
  // floor(): exact, so each fraction below is the scalar path's. A point too far for an int32
  // gets INT_MIN, and so the border's tile.
  const __m256 floor_x = _mm256_floor_ps(gx);
  const __m256 floor_y = _mm256_floor_ps(gy);
  const __m256i ix = _mm256_cvttps_epi32(floor_x);
  const __m256i iy = _mm256_cvttps_epi32(floor_y);
  // Each point's tile, clamped into the grid's border: invalid lanes too, so every lane's slot
  // lies in tile_offsets_, and a point off the grid reads a border tile's -1.
  const __m256i minus_one = _mm256_set1_epi32(-1);
  const __m256i tx =
      _mm256_min_epi32(_mm256_max_epi32(_mm256_srai_epi32(ix, kTileShift), minus_one),
                       _mm256_set1_epi32(texture.tiles_x_));
  const __m256i ty =
      _mm256_min_epi32(_mm256_max_epi32(_mm256_srai_epi32(iy, kTileShift), minus_one),
                       _mm256_set1_epi32(texture.tiles_y_));
  const __m256i slot =
      _mm256_add_epi32(_mm256_sll_epi32(ty, _mm_cvtsi32_si128(texture.slot_row_shift_)), tx);
  const std::int32_t* slots = texture.tile_offsets_.data() + texture.TileSlot(0, 0);
  const __m256i zero = _mm256_setzero_si256();
  // Eight points of a run mostly lie in one tile: then one offset is read, not gathered.
  const __m256i first_slot = _mm256_permutevar8x32_epi32(slot, zero);
  const __m256i offset =
      _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(slot, first_slot))) == 0xFF
          ? _mm256_set1_epi32(slots[_mm256_cvtsi256_si32(slot)])
          : _mm256_mask_i32gather_epi32(zero, slots, slot, valid_i, 4);
  if (_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_and_si256(offset, valid_i))) != 0) {
    return false;  // off the grid, or a tile not baked yet (offset -1)
  }
  static_assert(kStride == (1 << kTileShift) + 1);
  const __m256i mask = _mm256_set1_epi32(kTileMask);
  const __m256i row = _mm256_and_si256(iy, mask);
  const __m256i within =
      _mm256_add_epi32(_mm256_add_epi32(_mm256_slli_epi32(row, kTileShift), row),  // row * kStride
                       _mm256_and_si256(ix, mask));
  const __m256i address = _mm256_add_epi32(offset, within);
  const auto* arena =
      reinterpret_cast<const int*>(texture.arena_.data());  // NOLINT: byte-addressed gather
  const __m256i top_pair = _mm256_mask_i32gather_epi32(zero, arena, address, valid_i, 1);
  const __m256i bottom_pair = _mm256_mask_i32gather_epi32(
      zero, arena, _mm256_add_epi32(address, _mm256_set1_epi32(kStride)), valid_i, 1);
  const __m256i low_byte = _mm256_set1_epi32(0xFF);
  // Byte 1 of each lane into its byte 0, the rest zero.
  const __m256i second_byte =
      _mm256_setr_epi8(1, -1, -1, -1, 5, -1, -1, -1, 9, -1, -1, -1, 13, -1, -1, -1, 1, -1, -1, -1,
                       5, -1, -1, -1, 9, -1, -1, -1, 13, -1, -1, -1);
  const __m256 t00 = _mm256_cvtepi32_ps(_mm256_and_si256(top_pair, low_byte));
  const __m256 t10 = _mm256_cvtepi32_ps(_mm256_shuffle_epi8(top_pair, second_byte));
  const __m256 t01 = _mm256_cvtepi32_ps(_mm256_and_si256(bottom_pair, low_byte));
  const __m256 t11 = _mm256_cvtepi32_ps(_mm256_shuffle_epi8(bottom_pair, second_byte));
  const __m256 ax = _mm256_sub_ps(gx, floor_x);
  const __m256 ay = _mm256_sub_ps(gy, floor_y);
  const __m256 top = _mm256_add_ps(t00, _mm256_mul_ps(ax, _mm256_sub_ps(t10, t00)));
  const __m256 bottom = _mm256_add_ps(t01, _mm256_mul_ps(ax, _mm256_sub_ps(t11, t01)));
  const __m256 level = _mm256_add_ps(top, _mm256_mul_ps(ay, _mm256_sub_ps(bottom, top)));
  if (_mm256_movemask_ps(valid) == 0xFF) {
    StoreLanes(out, level, lanes, used);  // the common case: every pixel sees the floor
  } else {
    StoreLanes(out, _mm256_blendv_ps(LoadLanes(otherwise, lanes, used), level, valid), lanes, used);
  }
  return true;
}

namespace {

// Periodic::At for eight columns of a row, operation for operation.
__attribute__((target("avx2"), always_inline)) inline __m256 PeriodicAtAvx2(
    const mottle::Periodic& row, const FloorTexture::MottleColumns::Octave& columns,
    std::size_t i) {
  const __m256i i0 =
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&columns.i0[i]));  // NOLINT
  const __m256i i1 =
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&columns.i1[i]));  // NOLINT
  const __m256 ax = _mm256_loadu_ps(&columns.ax[i]);
  const __m256 a0 = _mm256_i32gather_ps(row.row0(), i0, 4);
  const __m256 a1 = _mm256_i32gather_ps(row.row0(), i1, 4);
  const __m256 b0 = _mm256_i32gather_ps(row.row1(), i0, 4);
  const __m256 b1 = _mm256_i32gather_ps(row.row1(), i1, 4);
  const __m256 top = _mm256_add_ps(a0, _mm256_mul_ps(ax, _mm256_sub_ps(a1, a0)));
  const __m256 bottom = _mm256_add_ps(b0, _mm256_mul_ps(ax, _mm256_sub_ps(b1, b0)));
  return _mm256_add_ps(top, _mm256_mul_ps(_mm256_set1_ps(row.ay()), _mm256_sub_ps(bottom, top)));
}

}  // namespace

// Bake's loop over a row, ShadeAt's arithmetic in its order eight texels at a time: returns
// how many it shaded (a multiple of 8).
__attribute__((target("avx2"))) std::size_t FloorTexture::Vectors::ShadeRowAvx2(
    const FloorTexture& texture, const MottleRow& mottle, const MottleColumns& columns,
    const float* paint, std::uint8_t* out) {
  const __m256 floor_level = _mm256_set1_ps(static_cast<float>(texture.look_.floor_level_dn));
  const __m256 contrast = _mm256_set1_ps(static_cast<float>(texture.look_.mottle));
  const __m256 paint_level = _mm256_set1_ps(static_cast<float>(texture.look_.paint_level_dn));
  const __m256 one = _mm256_set1_ps(1.0f);
  std::size_t i = 0;
  for (; i + 8 <= static_cast<std::size_t>(kStride); i += 8) {
    const __m256 fine =
        texture.detail_.fine_mottle
            ? _mm256_mul_ps(_mm256_set1_ps(0.6f), PeriodicAtAvx2(mottle.fine, columns.fine, i))
            : _mm256_setzero_ps();
    const __m256 mottled = _mm256_add_ps(
        fine,
        _mm256_mul_ps(_mm256_set1_ps(0.4f), PeriodicAtAvx2(mottle.coarse, columns.coarse, i)));
    const __m256 floor =
        _mm256_mul_ps(floor_level, _mm256_add_ps(one, _mm256_mul_ps(contrast, mottled)));
    const __m256 shade = _mm256_add_ps(
        floor, _mm256_mul_ps(_mm256_loadu_ps(paint + i), _mm256_sub_ps(paint_level, floor)));
    // std::clamp's result for a number (the shade never is NaN), then rounded as Bake rounds.
    const __m256 level = _mm256_add_ps(
        _mm256_max_ps(_mm256_min_ps(shade, _mm256_set1_ps(255.0f)), _mm256_setzero_ps()),
        _mm256_set1_ps(0.5f));
    const __m256i ints = _mm256_cvttps_epi32(level);
    const __m128i words =
        _mm_packus_epi32(_mm256_castsi256_si128(ints), _mm256_extracti128_si256(ints, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i),  // NOLINT: unaligned 8 bytes
                     _mm_packus_epi16(words, words));
  }
  return i;
}

CYCLOPS_AVX512_BEGIN

// SampleRotatedAvx2 sixteen lanes at a time: the same operations in the same order (this file
// is built without contracting multiplies and adds into FMAs), so the same bits.
CYCLOPS_AVX512 void FloorTexture::Vectors::SampleRotatedAvx512(
    const FloorTexture& texture, float gx0, float gy0, float c, float s, const float* fx,
    const float* fy, const float* otherwise, int n, float* out) {
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    if (!SampleSixteenAvx512(texture, gx0, gy0, c, s, fx + i, fy + i, otherwise + i, out + i)) {
      SampleRotatedAvx2(texture, gx0, gy0, c, s, fx + i, fy + i, otherwise + i, 16, out + i);
    }
  }
  if (i < n && !SampleSixteenAvx512(texture, gx0, gy0, c, s, fx + i, fy + i, otherwise + i, out + i,
                                    n - i)) {
    SampleRotatedAvx2(texture, gx0, gy0, c, s, fx + i, fy + i, otherwise + i, n - i, out + i);
  }
}

CYCLOPS_AVX512 __attribute__((always_inline)) inline bool
FloorTexture::Vectors::SampleSixteenAvx512(const FloorTexture& texture, float gx0, float gy0,
                                           float c, float s, const float* fx, const float* fy,
                                           const float* otherwise, float* out, int lanes) {
  // Lanes past `lanes` are read as NaN (nothing seen) and not written.
  const auto used = static_cast<__mmask16>(lanes >= 16 ? 0xFFFFu : (1u << lanes) - 1u);
  const __m512 nan = _mm512_set1_ps(std::numeric_limits<float>::quiet_NaN());
  const __m512 x = _mm512_mask_loadu_ps(nan, used, fx);
  const __m512 y = _mm512_mask_loadu_ps(nan, used, fy);
  const __mmask16 valid = _mm512_cmp_ps_mask(x, x, _CMP_ORD_Q);
  if (valid == 0) {
    _mm512_mask_storeu_ps(out, used, _mm512_mask_loadu_ps(nan, used, otherwise));
    return true;
  }
  const __m512 vc = _mm512_set1_ps(c);
  const __m512 vs = _mm512_set1_ps(s);
  const __m512 gx =
      _mm512_sub_ps(_mm512_add_ps(_mm512_set1_ps(gx0), _mm512_mul_ps(vc, x)), _mm512_mul_ps(vs, y));
  const __m512 gy =
      _mm512_add_ps(_mm512_add_ps(_mm512_set1_ps(gy0), _mm512_mul_ps(vs, x)), _mm512_mul_ps(vc, y));
  // floor() as an integer, and the fraction above it: both exact, so the scalar path's values.
  // (A fraction of zero may come out as -0, which the interpolation below turns into the same
  // level.) A point too far for an int32 gets INT_MIN, and so a tile off the grid.
  constexpr int kFloor = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
  const __m512i ix = _mm512_cvt_roundps_epi32(gx, kFloor);
  const __m512i iy = _mm512_cvt_roundps_epi32(gy, kFloor);
  const __m512 ax = _mm512_reduce_ps(gx, kFloor);
  const __m512 ay = _mm512_reduce_ps(gy, kFloor);
  const __m512i zero = _mm512_setzero_si512();
  const std::uint8_t* arena = texture.arena_.data();
  __m512i top_pair;
  __m512i bottom_pair;
  // Sixteen points of a run mostly lie in one tile: the first point's. Then its offset is read
  // once, and each point's texel is its offset from the tile's corner.
  const __m512i ix0 = _mm512_broadcastd_epi32(_mm512_castsi512_si128(ix));
  const __m512i iy0 = _mm512_broadcastd_epi32(_mm512_castsi512_si128(iy));
  const __m512i apart = _mm512_or_si512(_mm512_xor_si512(ix, ix0), _mm512_xor_si512(iy, iy0));
  if ((valid & 1u) != 0 &&
      _mm512_mask_testn_epi32_mask(valid, apart, _mm512_set1_epi32(~kTileMask)) == valid) {
    const std::int32_t tx = _mm_cvtsi128_si32(_mm512_castsi512_si128(ix)) >> kTileShift;
    const std::int32_t ty = _mm_cvtsi128_si32(_mm512_castsi512_si128(iy)) >> kTileShift;
    if (tx < 0 || ty < 0 || tx >= texture.tiles_x_ || ty >= texture.tiles_y_) {
      return false;
    }
    const std::int32_t offset = texture.tile_offsets_[texture.TileSlot(tx, ty)];
    if (offset < 0) {
      return false;  // not baked yet
    }
    // texel = offset + (iy - 64 ty) * kStride + (ix - 64 tx), within the grid's int32 range.
    const std::int32_t corner = offset - (ty * kTileTexels * kStride) - (tx * kTileTexels);
    const __m512i texel = _mm512_add_epi32(_mm512_add_epi32(_mm512_slli_epi32(iy, kTileShift), iy),
                                           _mm512_add_epi32(ix, _mm512_set1_epi32(corner)));
    top_pair = _mm512_mask_i32gather_epi32(zero, valid, texel, arena, 1);
    bottom_pair = _mm512_mask_i32gather_epi32(zero, valid, texel, arena + kStride, 1);
  } else {
    // Each point's tile, clamped into the grid's border as on the AVX2 path.
    const __m512i minus_one = _mm512_set1_epi32(-1);
    const __m512i tx =
        _mm512_min_epi32(_mm512_max_epi32(_mm512_srai_epi32(ix, kTileShift), minus_one),
                         _mm512_set1_epi32(texture.tiles_x_));
    const __m512i ty =
        _mm512_min_epi32(_mm512_max_epi32(_mm512_srai_epi32(iy, kTileShift), minus_one),
                         _mm512_set1_epi32(texture.tiles_y_));
    const __m512i slot =
        _mm512_add_epi32(_mm512_sll_epi32(ty, _mm_cvtsi32_si128(texture.slot_row_shift_)), tx);
    const std::int32_t* slots = texture.tile_offsets_.data() + texture.TileSlot(0, 0);
    const __m512i offset = _mm512_mask_i32gather_epi32(zero, valid, slot, slots, 4);
    if (_mm512_mask_cmplt_epi32_mask(valid, offset, zero) != 0) {
      return false;  // off the grid, or a tile not baked yet
    }
    const __m512i mask = _mm512_set1_epi32(kTileMask);
    const __m512i row = _mm512_and_si512(iy, mask);
    const __m512i within = _mm512_add_epi32(
        _mm512_add_epi32(_mm512_slli_epi32(row, kTileShift), row), _mm512_and_si512(ix, mask));
    const __m512i address = _mm512_add_epi32(offset, within);
    top_pair = _mm512_mask_i32gather_epi32(zero, valid, address, arena, 1);
    bottom_pair = _mm512_mask_i32gather_epi32(zero, valid, address, arena + kStride, 1);
  }
  const __m512i low_byte = _mm512_set1_epi32(0xFF);
  const __m512i second_byte = _mm512_broadcast_i32x4(
      _mm_setr_epi8(1, -1, -1, -1, 5, -1, -1, -1, 9, -1, -1, -1, 13, -1, -1, -1));
  const __m512 t00 = _mm512_cvtepi32_ps(_mm512_and_si512(top_pair, low_byte));
  const __m512 t10 = _mm512_cvtepi32_ps(_mm512_shuffle_epi8(top_pair, second_byte));
  const __m512 t01 = _mm512_cvtepi32_ps(_mm512_and_si512(bottom_pair, low_byte));
  const __m512 t11 = _mm512_cvtepi32_ps(_mm512_shuffle_epi8(bottom_pair, second_byte));
  const __m512 top = _mm512_add_ps(t00, _mm512_mul_ps(ax, _mm512_sub_ps(t10, t00)));
  const __m512 bottom = _mm512_add_ps(t01, _mm512_mul_ps(ax, _mm512_sub_ps(t11, t01)));
  const __m512 level = _mm512_add_ps(top, _mm512_mul_ps(ay, _mm512_sub_ps(bottom, top)));
  // Where every lane sees the floor, `otherwise` is not read: one stream of memory fewer.
  if (valid == used) {
    _mm512_mask_storeu_ps(out, used, level);
  } else {
    _mm512_mask_storeu_ps(
        out, used, _mm512_mask_blend_ps(valid, _mm512_maskz_loadu_ps(used, otherwise), level));
  }
  return true;
}

CYCLOPS_AVX512_END

const FloorTexture::Kernels* FloorTexture::VectorKernels(VectorWidth width) {
  static constexpr Kernels kAvx2{&Vectors::ShadeRowAvx2, &Vectors::SampleRotatedAvx2};
  static constexpr Kernels kAvx512{&Vectors::ShadeRowAvx2, &Vectors::SampleRotatedAvx512};
  return X86Kernels<Kernels>(width, &kAvx512, &kAvx2);
}

}  // namespace cyclops::sim

#include "cyclops/perception/bilinear_remap.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "cyclops/common/cpu_features.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace cyclops::perception {
namespace {

constexpr int kFractionBits = 5;  // cv::remap's INTER_BITS
constexpr int kFractions = 1 << kFractionBits;
constexpr int kWeightBits = 2 * kFractionBits;

inline std::uint8_t Blend(int top_left, int top_right, int bottom_left, int bottom_right,
                          unsigned frac) {
  const int fy = static_cast<int>(frac >> kFractionBits);
  const int fx = static_cast<int>(frac & (kFractions - 1));
  const int sum = (top_left * (kFractions - fx) + top_right * fx) * (kFractions - fy) +
                  (bottom_left * (kFractions - fx) + bottom_right * fx) * fy;
  return static_cast<std::uint8_t>((sum + (1 << (kWeightBits - 1))) >> kWeightBits);
}

}  // namespace

BilinearRemap::BilinearRemap(const cv::Mat& map_xy, const cv::Mat& map_frac, cv::Size frame_size)
    : frame_size_(frame_size), view_size_(map_xy.size()), vectors_(CpuVectorWidth()) {
  CV_Assert(map_xy.type() == CV_16SC2 && map_frac.type() == CV_16UC1 &&
            map_frac.size() == map_xy.size());
  const int w = frame_size.width;
  const int h = frame_size.height;
  const auto frame_bytes = static_cast<std::int64_t>(w) * h;
  const auto pixels = static_cast<std::size_t>(view_size_.area());
  offsets_.resize(pixels);
  fracs_.resize(pixels);
  std::size_t i = 0;
  for (int v = 0; v < view_size_.height; ++v) {
    for (int u = 0; u < view_size_.width; ++u, ++i) {
      const cv::Vec2s& xy = map_xy.at<cv::Vec2s>(v, u);
      const auto frac = static_cast<std::uint16_t>(map_frac.at<std::uint16_t>(v, u) &
                                                   (kFractions * kFractions - 1));
      const int x = xy[0];
      const int y = xy[1];
      fracs_[i] = frac;
      // The vector path reads four bytes at each row's read: they must all lie in the frame.
      const bool inside = x >= 0 && y >= 0 && x + 1 < w && y + 1 < h &&
                          static_cast<std::int64_t>(y + 1) * w + x + 4 <= frame_bytes;
      if (inside) {
        offsets_[i] = y * w + x;
      } else {
        offsets_[i] = 0;
        edges_.push_back({static_cast<std::int32_t>(i), xy[0], xy[1], frac});
      }
    }
  }
  if (CpuHasAvx512Vbmi()) {
    FindWindows();
  }
}

void BilinearRemap::FindWindows() {
  const std::int32_t w = frame_size_.width;
  const auto frame_bytes = static_cast<std::int64_t>(w) * frame_size_.height;
  std::vector<char> edge(offsets_.size(), 0);
  for (const EdgePixel& e : edges_) {
    edge[static_cast<std::size_t>(e.index)] = 1;
  }
  windows_.assign(offsets_.size() / 16, Window{});
  for (std::size_t group = 0; group < windows_.size(); ++group) {
    const std::size_t first = 16 * group;
    std::int32_t row_min = std::numeric_limits<std::int32_t>::max();
    std::int32_t row_max = std::numeric_limits<std::int32_t>::min();
    std::int32_t column_min = row_min;
    std::int32_t column_max = row_max;
    bool inside = true;
    for (std::size_t k = first; k < first + 16; ++k) {
      inside = inside && edge[k] == 0;
      row_min = std::min(row_min, offsets_[k] / w);
      row_max = std::max(row_max, offsets_[k] / w);
      column_min = std::min(column_min, offsets_[k] % w);
      column_max = std::max(column_max, offsets_[k] % w);
    }
    // Two rows of tops (the bottoms one lower), each pixel's pair of reads within 64 bytes, and
    // the third row's 64 bytes inside the frame.
    const std::int32_t base = row_min * w + column_min;
    if (!inside || row_max - row_min > 1 || column_max + 1 - column_min > 63 ||
        static_cast<std::int64_t>(base) + 2 * static_cast<std::int64_t>(w) + 64 > frame_bytes) {
      continue;
    }
    Window& window = windows_[group];
    window.base = base;
    for (std::size_t k = 0; k < 16; ++k) {
      const std::int32_t offset = offsets_[first + k];
      const auto read =
          static_cast<std::uint8_t>(64 * (offset / w - row_min) + offset % w - column_min);
      window.index[4 * k] = read;
      window.index[4 * k + 2] = static_cast<std::uint8_t>(read + 1);
    }
  }
}

void BilinearRemap::AllowVectors(VectorWidth widest) {
  vectors_ = AtMostCpus(widest);
}

bool BilinearRemap::Accepts(const cv::Mat& frame) const {
  return frame.type() == CV_8UC1 && frame.dims == 2 && frame.size() == frame_size_ &&
         frame.isContinuous() && !offsets_.empty();
}

void BilinearRemap::Apply(const cv::Mat& frame, cv::Mat& view) const {
  CV_Assert(Accepts(frame));
  view.create(view_size_, CV_8UC1);
  if (!view.isContinuous()) {
    view = cv::Mat(view_size_, CV_8UC1);
  }
  const std::uint8_t* in = frame.ptr<std::uint8_t>();
  std::uint8_t* out = view.ptr<std::uint8_t>();
  std::size_t done = 0;
  if (vectors_ == VectorWidth::kAvx512) {
    done = windows_.empty() ? ApplyAvx512(in, out) : ApplyAvx512Windows(in, out);
  }
  if (vectors_ != VectorWidth::kNone) {
    done += ApplyAvx2(in, out, done);
  }
  ApplyScalar(in, out, done);
  const int w = frame_size_.width;
  const int h = frame_size_.height;
  const auto read = [&](int x, int y) -> int {
    return x >= 0 && y >= 0 && x < w && y < h ? in[static_cast<std::ptrdiff_t>(y) * w + x] : 0;
  };
  for (const EdgePixel& e : edges_) {
    const bool all_outside = e.x >= w || e.x + 1 < 0 || e.y >= h || e.y + 1 < 0;
    out[static_cast<std::size_t>(e.index)] =
        all_outside ? std::uint8_t{0}
                    : Blend(read(e.x, e.y), read(e.x + 1, e.y), read(e.x, e.y + 1),
                            read(e.x + 1, e.y + 1), e.frac);
  }
}

void BilinearRemap::ApplyScalar(const std::uint8_t* frame, std::uint8_t* view,
                                std::size_t first) const {
  const std::ptrdiff_t w = frame_size_.width;
  const std::size_t n = offsets_.size();
  for (std::size_t i = first; i < n; ++i) {
    const std::uint8_t* p = frame + offsets_[i];
    view[i] = Blend(p[0], p[1], p[w], p[w + 1], fracs_[i]);
  }
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) std::size_t BilinearRemap::ApplyAvx2(const std::uint8_t* frame,
                                                                     std::uint8_t* view,
                                                                     std::size_t first) const {
  const std::size_t n = offsets_.size();
  const auto* base = reinterpret_cast<const int*>(frame);
  const __m256i row = _mm256_set1_epi32(frame_size_.width);
  // Each lane's first two bytes (a row's two reads) widened to two 16-bit lanes.
  const __m256i pair_bytes =
      _mm256_setr_epi8(0, -1, 1, -1, 4, -1, 5, -1, 8, -1, 9, -1, 12, -1, 13, -1, 0, -1, 1, -1, 4,
                       -1, 5, -1, 8, -1, 9, -1, 12, -1, 13, -1);
  const __m256i half = _mm256_set1_epi32(1 << (kWeightBits - 1));
  const __m128i low_bits = _mm_set1_epi16(kFractions - 1);
  const __m128i whole = _mm_set1_epi16(kFractions);
  std::size_t i = first;
  for (; i + 8 <= n; i += 8) {
    const __m256i offset =
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(offsets_.data() + i));
    const __m128i frac = _mm_loadu_si128(reinterpret_cast<const __m128i*>(fracs_.data() + i));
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

CYCLOPS_AVX512_BEGIN

// A value in both 16-bit halves of each lane.
CYCLOPS_AVX512 __attribute__((always_inline)) inline __m512i InBothHalves(__m512i v) {
  return _mm512_or_si512(v, _mm512_slli_epi32(v, 16));
}

// ApplyAvx2's arithmetic for sixteen pixels, from each one's two reads of its top row and two
// of its bottom row as 16-bit pairs: the weights as 16-bit pairs in each 32-bit lane, built by
// shifts instead of unpacking.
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

CYCLOPS_AVX512 std::size_t BilinearRemap::ApplyAvx512(const std::uint8_t* frame,
                                                      std::uint8_t* view) const {
  const std::size_t n = offsets_.size();
  const __m512i row = _mm512_set1_epi32(frame_size_.width);
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    BlendGathered(frame, offsets_.data() + i, row, fracs_.data() + i, view + i);
  }
  return i;
}

// ApplyAvx512, but where a sixteen's reads lie in a window of its frame (windows_), they are
// three 64-byte loads, its rows r, r + 1 and r + 2, and two byte permutes of them instead of two
// gathers: the same bytes.
__attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vbmi,avx2"))) std::size_t
BilinearRemap::ApplyAvx512Windows(const std::uint8_t* frame, std::uint8_t* view) const {
  const std::size_t n = offsets_.size();
  const __m512i row = _mm512_set1_epi32(frame_size_.width);
  const std::ptrdiff_t w = frame_size_.width;
  // The first and third byte of each lane: a row's two reads, each as a 16-bit lane.
  constexpr __mmask64 kPairBytes = 0x5555555555555555ULL;
  std::size_t i = 0;
  for (std::size_t group = 0; i + 16 <= n; i += 16, ++group) {
    const std::int32_t base = windows_[group].base;
    if (base >= 0) {
      const std::uint8_t* at = frame + base;
      const __m512i first = _mm512_loadu_si512(at);
      const __m512i second = _mm512_loadu_si512(at + w);
      const __m512i third = _mm512_loadu_si512(at + 2 * w);
      const __m512i index = _mm512_loadu_si512(windows_[group].index.data());
      BlendSixteen(_mm512_maskz_permutex2var_epi8(kPairBytes, first, index, second),
                   _mm512_maskz_permutex2var_epi8(kPairBytes, second, index, third),
                   fracs_.data() + i, view + i);
    } else {
      BlendGathered(frame, offsets_.data() + i, row, fracs_.data() + i, view + i);
    }
  }
  return i;
}

CYCLOPS_AVX512_END
#else
std::size_t BilinearRemap::ApplyAvx2(const std::uint8_t* /*frame*/, std::uint8_t* /*view*/,
                                     std::size_t /*first*/) const {
  return 0;
}
std::size_t BilinearRemap::ApplyAvx512Windows(const std::uint8_t* /*frame*/,
                                              std::uint8_t* /*view*/) const {
  return 0;
}
std::size_t BilinearRemap::ApplyAvx512(const std::uint8_t* /*frame*/,
                                       std::uint8_t* /*view*/) const {
  return 0;
}
#endif

}  // namespace cyclops::perception

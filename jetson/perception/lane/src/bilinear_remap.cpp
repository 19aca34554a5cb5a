#include "cyclops/perception/bilinear_remap.hpp"

#include <algorithm>
#include <limits>

#include "bilinear_remap_kernels.hpp"

namespace cyclops::perception {

using remap::Blend;
using remap::kFractions;
using remap::kWindowBytes;
using remap::kWindowPixels;

BilinearRemap::BilinearRemap(const cv::Mat& map_xy, const cv::Mat& map_frac, cv::Size frame_size)
    : frame_size_(frame_size), view_size_(map_xy.size()) {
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
      // Vector kernels may read four bytes at each row's read: they must all lie in the frame.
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
  AllowVectors(VectorWidth::k512);
}

void BilinearRemap::FindWindows() {
  const std::int32_t w = frame_size_.width;
  const auto frame_bytes = static_cast<std::int64_t>(w) * frame_size_.height;
  std::vector<char> edge(offsets_.size(), 0);
  for (const EdgePixel& e : edges_) {
    edge[static_cast<std::size_t>(e.index)] = 1;
  }
  const std::size_t groups = offsets_.size() / kWindowPixels;
  window_bases_.assign(groups, -1);
  window_reads_.assign(groups * kWindowBytes, 0);
  for (std::size_t group = 0; group < groups; ++group) {
    const std::size_t first = kWindowPixels * group;
    std::int32_t row_min = std::numeric_limits<std::int32_t>::max();
    std::int32_t row_max = std::numeric_limits<std::int32_t>::min();
    std::int32_t column_min = row_min;
    std::int32_t column_max = row_max;
    bool inside = true;
    for (std::size_t k = first; k < first + kWindowPixels; ++k) {
      inside = inside && edge[k] == 0;
      row_min = std::min(row_min, offsets_[k] / w);
      row_max = std::max(row_max, offsets_[k] / w);
      column_min = std::min(column_min, offsets_[k] % w);
      column_max = std::max(column_max, offsets_[k] % w);
    }
    // Two rows of tops (the bottoms one lower), each pixel's pair of reads within 64 bytes, and
    // the third row's 64 bytes inside the frame.
    const std::int32_t base = row_min * w + column_min;
    constexpr auto kBytes = static_cast<std::int32_t>(kWindowBytes);
    if (!inside || row_max - row_min > 1 || column_max + 1 - column_min > kBytes - 1 ||
        static_cast<std::int64_t>(base) + 2 * static_cast<std::int64_t>(w) + kBytes > frame_bytes) {
      continue;
    }
    window_bases_[group] = base;
    std::uint8_t* reads = window_reads_.data() + group * kWindowBytes;
    for (std::size_t k = 0; k < kWindowPixels; ++k) {
      const std::int32_t offset = offsets_[first + k];
      const auto read =
          static_cast<std::uint8_t>(kBytes * (offset / w - row_min) + offset % w - column_min);
      reads[4 * k] = read;
      reads[4 * k + 2] = static_cast<std::uint8_t>(read + 1);
    }
  }
}

void BilinearRemap::AllowVectors(VectorWidth widest) {
  kernels_ = offsets_.empty() ? nullptr : remap::VectorKernels(AtMostCpus(widest));
  if (kernels_ != nullptr && kernels_->reads_windows && window_bases_.empty()) {
    FindWindows();
  }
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
  const std::ptrdiff_t w = frame_size_.width;
  const std::size_t n = offsets_.size();
  std::size_t done = 0;
  if (kernels_ != nullptr) {
    const remap::Run run{
        in, w, offsets_.data(), fracs_.data(), n, window_bases_.data(), window_reads_.data()};
    done = kernels_->blend(run, out);
  }
  // The portable kernel, for all or for the vectors' last few.
  for (std::size_t i = done; i < n; ++i) {
    const std::uint8_t* p = in + offsets_[i];
    out[i] = Blend(p[0], p[1], p[w], p[w + 1], fracs_[i]);
  }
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

}  // namespace cyclops::perception

#include "cyclops/perception/view_binariser.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include "row_scan.hpp"
#include "view_binariser_kernels.hpp"

namespace cyclops::perception {
namespace {

// Row i of n with OpenCV's default border (BORDER_REFLECT_101: ...2 1 | 0 1 2 ... n-1 | n-2...).
int Mirrored(int i, int n) {
  if (i < 0) {
    return -i;
  }
  return i >= n ? 2 * n - 2 - i : i;
}

int Clamped(int i, int n) {
  return std::clamp(i, 0, n - 1);
}

// The loops built for the baseline: SSE2 on x86-64, NEON on AArch64.
namespace portable {
#define CYCLOPS_LOOPS_TARGET
#include "view_binariser_loops.inc"
#undef CYCLOPS_LOOPS_TARGET
constexpr binarise::Kernels kKernels{&AcrossFive,  &AcrossThree, &DownFive,           &DownThree,
                                     &Differences, &AddRow,      &MoveDownAndCompare, &AboveLevel};
}  // namespace portable

}  // namespace

const binarise::Kernels& binarise::PortableKernels() {
  return portable::kKernels;
}

bool ViewBinariser::Supports(const Params& params) {
  const bool blur =
      params.blur_kernel_px == 1 || params.blur_kernel_px == 3 || params.blur_kernel_px == 5;
  const bool box = !params.adaptive ||
                   (params.box_px % 2 == 1 && params.box_px >= 3 && params.box_px <= kMaxBoxPx);
  return blur && box && params.threshold_dn >= 0 && params.threshold_dn <= 255;
}

ViewBinariser::ViewBinariser(const Params& params) : params_(params) {
  AllowVectors(VectorWidth::k512);
}

void ViewBinariser::AllowVectors(VectorWidth widest) {
  const binarise::Kernels* vectors = binarise::VectorKernels(widest);
  kernels_ = vectors != nullptr ? vectors : &binarise::PortableKernels();
  row_kernels_ = row_scan::VectorKernels(widest);
}

void ViewBinariser::Blur(const cv::Mat& view) {
  const int w = width_;
  const int h = height_;
  const auto wu = static_cast<std::size_t>(w);
  blurred_.resize(wu * static_cast<std::size_t>(h));
  const int k = params_.blur_kernel_px;
  if (k == 1) {
    for (int v = 0; v < h; ++v) {
      std::memcpy(blurred_.data() + static_cast<std::size_t>(v) * wu, view.ptr<std::uint8_t>(v),
                  wu);
    }
    return;
  }
  const int r = k / 2;
  padded_.resize(wu + 2 * static_cast<std::size_t>(r));
  across_.resize(blurred_.size());
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* row = view.ptr<std::uint8_t>(v);
    std::uint8_t* p = padded_.data();
    std::memcpy(p + r, row, wu);
    for (int i = 1; i <= r; ++i) {
      p[r - i] = row[Mirrored(-i, w)];
      p[r + w - 1 + i] = row[Mirrored(w - 1 + i, w)];
    }
    std::uint16_t* out = across_.data() + static_cast<std::size_t>(v) * wu;
    (k == 5 ? kernels_->across_five : kernels_->across_three)(p, wu, out);
  }
  const auto across_row = [&](int v) {
    return across_.data() + static_cast<std::size_t>(Mirrored(v, h)) * wu;
  };
  for (int v = 0; v < h; ++v) {
    std::uint8_t* out = blurred_.data() + static_cast<std::size_t>(v) * wu;
    if (k == 5) {
      kernels_->down_five(across_row(v - 2), across_row(v - 1), across_row(v), across_row(v + 1),
                          across_row(v + 2), wu, out);
    } else {
      kernels_->down_three(across_row(v - 1), across_row(v), across_row(v + 1), wu, out);
    }
  }
}

void ViewBinariser::BoxAlongRows() {
  const auto wu = static_cast<std::size_t>(width_);
  const auto hu = static_cast<std::size_t>(height_);
  const auto r = static_cast<std::size_t>(params_.box_px / 2);
  const auto box = static_cast<std::size_t>(params_.box_px);
  const std::size_t padded_n = wu + 2 * r;
  padded_.resize(padded_n);
  running_.resize(padded_n + 1);
  running_[0] = 0;
  row_box_.resize(hu * wu);
  for (std::size_t v = 0; v < hu; ++v) {
    const std::uint8_t* row = blurred_.data() + v * wu;
    std::uint8_t* p = padded_.data();
    std::memset(p, row[0], r);
    std::memcpy(p + r, row, wu);
    std::memset(p + r + wu, row[wu - 1], r);
    RunningSums(p, padded_n, running_.data() + 1, row_kernels_);
    kernels_->differences(running_.data(), box, wu, row_box_.data() + v * wu);
  }
}

void ViewBinariser::Apply(const cv::Mat& view, const cv::Mat& valid, cv::Mat& binary) {
  CV_Assert(view.type() == CV_8UC1 && valid.type() == CV_8UC1 && valid.size() == view.size());
  width_ = view.cols;
  height_ = view.rows;
  const int h = height_;
  const auto wu = static_cast<std::size_t>(width_);
  binary.create(h, width_, CV_8UC1);
  Blur(view);
  const auto blurred_row = [&](int v) {
    return blurred_.data() + static_cast<std::size_t>(v) * wu;
  };
  const int t = params_.threshold_dn;
  if (!params_.adaptive) {
    for (int v = 0; v < h; ++v) {
      kernels_->above_level(blurred_row(v), valid.ptr<std::uint8_t>(v), t, wu,
                            binary.ptr<std::uint8_t>(v));
    }
    return;
  }
  BoxAlongRows();
  const auto box_row = [&](int v) {
    return row_box_.data() + static_cast<std::size_t>(Clamped(v, h)) * wu;
  };
  const int r = params_.box_px / 2;
  box_.assign(wu, 0);
  for (int i = -r - 1; i < r; ++i) {  // the box above row 0, so that row 0 moves it down
    kernels_->add_row(box_row(i), wu, box_.data());
  }
  const std::int32_t area = params_.box_px * params_.box_px;
  for (int v = 0; v < h; ++v) {
    kernels_->move_down_and_compare(box_row(v + r), box_row(v - r - 1), blurred_row(v),
                                    valid.ptr<std::uint8_t>(v), area, t, wu, box_.data(),
                                    binary.ptr<std::uint8_t>(v));
  }
}

}  // namespace cyclops::perception

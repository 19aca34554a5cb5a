#pragma once

// The lane detector's binarisation of its bird's-eye view, its blur, threshold and valid mask
// in one pass over the view's rows where the configuration allows, bit for bit what
// cv::GaussianBlur, cv::boxFilter, cv::subtract, cv::threshold and cv::bitwise_and give for
// it (the tests compare them):
// - the blur OpenCV makes of a 3 or 5 px kernel with no sigma given: binomial weights 1-2-1 or
//   1-4-6-4-1 along rows and then columns, rounded once at the end, the border mirrored;
// - adaptive: a pixel is paint where it exceeds the rounded mean of the odd box around it (the
//   border replicated) by more than the offset; global: where it exceeds the level;
// - and only where the valid mask (0/1) is 1.
// Those libraries' general filters spend most of their time on bookkeeping for kernels of any
// size and type; these loops are the few sums that are left, and the compiler vectorises them,
// for the build's baseline and for the CPU's widest vectors.

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::perception {

namespace binarise {
struct Kernels;
}
namespace row_scan {
struct Kernels;
}

class ViewBinariser {
 public:
  struct Params {
    int blur_kernel_px = 5;  // 1 (none), 3 or 5
    bool adaptive = true;
    int box_px = 25;        // adaptive: odd, 3 to kMaxBoxPx
    int threshold_dn = 30;  // adaptive: the offset; global: the level (0..255)
  };
  // Larger boxes would round their mean differently from OpenCV's float scale.
  static constexpr int kMaxBoxPx = 101;

  // Whether these parameters are ones this binariser reproduces.
  static bool Supports(const Params& params);

  explicit ViewBinariser(const Params& params);

  // `view` is CV_8UC1, `valid` CV_8UC1 of its size holding 0 or 1; `binary` is reallocated if
  // needed and receives 0 or 1.
  void Apply(const cv::Mat& view, const cv::Mat& valid, cv::Mat& binary);

  // The widest vectors Apply may use where the CPU has them (the default: the widest it has),
  // or none, the loops as built for the baseline: for tests and benchmarks.
  void AllowVectors(VectorWidth widest);

 private:
  void Blur(const cv::Mat& view);
  void BoxAlongRows();

  Params params_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> padded_;    // one row with its border
  std::vector<std::uint16_t> across_;   // the blur along rows, every row
  std::vector<std::uint8_t> blurred_;   // every row
  std::vector<std::uint16_t> running_;  // adaptive: one padded row's running sums
  std::vector<std::uint16_t> row_box_;  // adaptive: the box's sums along each row
  std::vector<std::uint32_t> box_;      // adaptive: the whole box's sums at the current row
  const binarise::Kernels* kernels_ = nullptr;
  const row_scan::Kernels* row_kernels_ = nullptr;  // nullptr: one by one
};

}  // namespace cyclops::perception

#pragma once

// The bird's-eye warp of a grey frame, bit for bit what cv::remap gives for the same fixed-point
// maps (cv::convertMaps' CV_16SC2 and CV_16UC1, INTER_LINEAR, a constant border of 0), in a
// fraction of its time where the CPU has vectors (docs/perception.md has the figures): the work
// cv::remap redoes on every frame (splitting the maps into blocks, testing each pixel against
// the border) is done once here, and what is left is each view pixel's four reads and their
// weights, many pixels at a time (the kernels: bilinear_remap_x86.cpp, bilinear_remap_neon.cpp).
// Where the kernels read windows, sixteen pixels whose reads lie in 64 bytes of three rows (most
// of a bird's-eye view) read them with three wide loads and byte permutes instead of sixteen
// pairs of reads. The interpolation is exactly OpenCV's: 1/32-pixel fractions, weights
// (32 - fy)(32 - fx) and so on, and the sum rounded to nearest. Without vectors the same loop
// runs one pixel at a time (for tests; the bird's-eye view then uses cv::remap).

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::perception {

namespace remap {
struct Kernels;
}

class BilinearRemap {
 public:
  BilinearRemap() = default;
  // `map_xy` (CV_16SC2, each view pixel's top-left source pixel) and `map_frac` (CV_16UC1,
  // 32 * fy + fx) as cv::convertMaps makes them, for frames of `frame_size`.
  BilinearRemap(const cv::Mat& map_xy, const cv::Mat& map_frac, cv::Size frame_size);

  // Whether Apply takes `frame`: 8-bit, one channel, the frame size, rows back to back.
  bool Accepts(const cv::Mat& frame) const;
  // Writes the view (reallocated to the maps' size if needed). `frame` must be accepted.
  void Apply(const cv::Mat& frame, cv::Mat& view) const;
  // The widest vectors Apply may use where the CPU has them (the default: the widest it has),
  // or none, one pixel at a time: for tests and benchmarks.
  void AllowVectors(VectorWidth widest);
  void AllowVectors(bool allow) { AllowVectors(allow ? VectorWidth::k512 : VectorWidth::kNone); }
  // Whether Apply runs many pixels at a time. One by one it is slower than cv::remap, which
  // has its own vector code on every CPU: callers use that instead.
  bool vectorised() const { return kernels_ != nullptr; }

 private:
  // A view pixel whose four reads are not all inside the frame, or whose 4-byte reads would
  // pass the frame's end: done alone, as cv::remap does, each read outside the frame as 0.
  struct EdgePixel {
    std::int32_t index;
    std::int16_t x;
    std::int16_t y;
    std::uint16_t frac;
  };

  void FindWindows();

  cv::Size frame_size_;
  cv::Size view_size_;
  // Per view pixel: the frame index of its top-left read (0 for an edge pixel, which is
  // redone) and its fraction.
  std::vector<std::int32_t> offsets_;
  std::vector<std::uint16_t> fracs_;
  std::vector<EdgePixel> edges_;
  // Made only for kernels that read them: per sixteen view pixels, the frame index of a window
  // of 64 bytes by three rows that holds all their reads (-1 where none does), and 64 bytes
  // of where in it each one's reads lie (remap::Run says how).
  std::vector<std::int32_t> window_bases_;
  std::vector<std::uint8_t> window_reads_;
  // The vector kernels, or nullptr: one pixel at a time.
  const remap::Kernels* kernels_ = nullptr;
};

}  // namespace cyclops::perception

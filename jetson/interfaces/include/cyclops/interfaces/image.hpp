#pragma once

// An 8-bit image in memory, shared rather than copied: what a camera hands to the truck
// program. It names no image library, so that the interfaces stay free of OpenCV; the OpenCV
// side wraps and unwraps it without a copy (cyclops/perception/mat_image.hpp).

#include <cstddef>
#include <cstdint>
#include <memory>

namespace cyclops {

struct Image {
  int rows = 0;
  int cols = 0;
  int channels = 0;            // 1 (grey) or 3 (BGR)
  std::size_t step_bytes = 0;  // from the start of one row to the next
  // Keeps the pixels alive for as long as any copy of the image lives.
  std::shared_ptr<const std::uint8_t> pixels;

  bool empty() const { return pixels == nullptr || rows <= 0 || cols <= 0; }
};

}  // namespace cyclops

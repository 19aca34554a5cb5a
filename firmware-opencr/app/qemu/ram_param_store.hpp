#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "cyclops/fw/hal/param_store.hpp"
#include "cyclops/fw/param_image.hpp"

namespace cyclops::fw::qemu {

// The mps2 board has no flash for parameters: an erased-flash stand-in in RAM, lost at reset.
class RamParamStore final : public hal::ParamStore {
 public:
  RamParamStore() { bytes_.fill(0xFF); }
  bool Read(std::span<std::uint8_t> out) override {
    std::fill(out.begin(), out.end(), std::uint8_t{0xFF});
    std::copy_n(bytes_.begin(), std::min(out.size(), bytes_.size()), out.begin());
    return true;
  }
  bool Write(std::span<const std::uint8_t> image) override {
    if (image.size() > bytes_.size()) {
      return false;
    }
    bytes_.fill(0xFF);
    std::copy(image.begin(), image.end(), bytes_.begin());
    return true;
  }

 private:
  std::array<std::uint8_t, kParamImageMaxSize> bytes_{};
};

}  // namespace cyclops::fw::qemu

#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "cyclops/fw/hal/param_store.hpp"
#include "cyclops/fw/param_image.hpp"

namespace cyclops::fw {

// A parameter store in RAM, lost at reset: for a board without flash for parameters (QEMU's
// mps2), the simulator's trucks and the core's tests. Starts erased (reads as 0xFF), as flash
// does; an image longer than any the core writes is refused, as a flash sector would.
class RamParamStore final : public hal::ParamStore {
 public:
  RamParamStore() { Erase(); }

  bool Read(std::span<std::uint8_t> out) override;
  bool Write(std::span<const std::uint8_t> image) override;

  // What the last write left.
  std::span<const std::uint8_t> stored() const { return {bytes_.data(), size_}; }

 private:
  void Erase();

  std::array<std::uint8_t, kParamImageMaxSize> bytes_{};
  std::size_t size_ = 0;
};

}  // namespace cyclops::fw

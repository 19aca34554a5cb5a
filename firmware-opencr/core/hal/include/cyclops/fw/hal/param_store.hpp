#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace cyclops::fw::hal {

// Non-volatile storage for one parameter image: a flash sector on the OpenCR, a file in the host
// build. The core frames the image (magic, version, CRC); the store only keeps bytes.
class ParamStore {
 public:
  // Fills `out` with the stored bytes (erased storage reads as 0xFF). False if unreadable.
  virtual bool Read(std::span<std::uint8_t> out) = 0;
  // Replaces the stored image. May stall the CPU for a flash erase, so the core calls it only
  // while the outputs are neutral. False if the write did not verify.
  virtual bool Write(std::span<const std::uint8_t> image) = 0;

 protected:
  ~ParamStore() = default;
};

}  // namespace cyclops::fw::hal

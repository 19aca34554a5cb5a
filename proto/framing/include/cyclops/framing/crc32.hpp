#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace cyclops::framing {

// CRC-32/ISO-HDLC (the zlib and Ethernet CRC): reflected polynomial 0x04C11DB7, initial value and
// final XOR 0xFFFFFFFF. Check value: Crc32("123456789") == 0xCBF43926.
class Crc32 {
 public:
  void Update(std::span<const std::uint8_t> bytes);
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

std::uint32_t ComputeCrc32(std::span<const std::uint8_t> bytes);

}  // namespace cyclops::framing

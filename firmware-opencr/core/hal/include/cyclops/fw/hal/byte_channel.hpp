#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace cyclops::fw::hal {

// The serial link to the Jetson: a UART with receive and transmit rings. Never blocks.
class ByteChannel {
 public:
  // Moves up to buffer.size() received bytes into `buffer`; returns how many.
  virtual std::size_t Read(std::span<std::uint8_t> buffer) = 0;
  // Room in the transmit ring. The core writes a frame only when all of it fits.
  virtual std::size_t WritableBytes() const = 0;
  // Queues bytes for transmission; bytes.size() <= WritableBytes().
  virtual void Write(std::span<const std::uint8_t> bytes) = 0;

 protected:
  ~ByteChannel() = default;
};

}  // namespace cyclops::fw::hal

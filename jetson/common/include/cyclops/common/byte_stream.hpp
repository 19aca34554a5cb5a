#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>

#include "cyclops/common/status.hpp"

namespace cyclops {

// A bidirectional byte pipe: a serial port on the truck, a pty or an in-memory pair in tests and
// simulation. Link protocols talk to this, never to a device library.
class ByteStream {
 public:
  virtual ~ByteStream() = default;

  // Reads what is available, up to buffer.size() bytes, waiting at most `timeout` for the first
  // byte. Returns 0 on timeout; an error when the stream is broken (it may recover later).
  virtual Result<std::size_t> Read(std::span<std::uint8_t> buffer,
                                   std::chrono::milliseconds timeout) = 0;

  // Writes all of `bytes`, or fails: a partial write would corrupt a frame.
  virtual Status Write(std::span<const std::uint8_t> bytes) = 0;
};

}  // namespace cyclops

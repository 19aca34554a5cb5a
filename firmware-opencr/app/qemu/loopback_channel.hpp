#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "cyclops/fw/hal/byte_channel.hpp"

namespace cyclops::fw::qemu {

// A byte ring, for in-guest tests that put a host endpoint on the other side of the firmware.
template <std::size_t N>
class Ring {
 public:
  std::size_t free() const { return N - size_; }
  std::size_t size() const { return size_; }
  void Push(std::span<const std::uint8_t> bytes) {
    for (const std::uint8_t b : bytes) {
      if (size_ < N) {
        data_[(head_ + size_++) % N] = b;
      }
    }
  }
  std::size_t Pop(std::span<std::uint8_t> out) {
    std::size_t n = 0;
    while (n < out.size() && size_ > 0) {
      out[n++] = data_[head_];
      head_ = (head_ + 1) % N;
      --size_;
    }
    return n;
  }

 private:
  std::array<std::uint8_t, N> data_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

// The firmware's end: reads what the test host sent, writes what the test host will read.
class LoopbackChannel final : public hal::ByteChannel {
 public:
  std::size_t Read(std::span<std::uint8_t> buffer) override { return to_firmware.Pop(buffer); }
  std::size_t WritableBytes() const override { return to_host.free(); }
  void Write(std::span<const std::uint8_t> bytes) override { to_host.Push(bytes); }

  Ring<1024> to_firmware;
  Ring<2048> to_host;
};

}  // namespace cyclops::fw::qemu

#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "cyclops/fw/hal/byte_channel.hpp"

namespace cyclops::fw::opencr {

// The link on USART6 at 921600 baud: the receive interrupt fills one ring, the transmit-empty
// interrupt drains the other. Each ring has one writer and one reader, so indices are the
// only shared state (single-producer, single-consumer, no locks).
class UartLink final : public hal::ByteChannel {
 public:
  static constexpr std::size_t kRingSize = 1024;  // a power of two

  // Not constexpr on purpose: a constant-initialised object with a vtable would go to .data,
  // its 2 KiB of zeroed rings copied from flash at boot, instead of to .bss.
  UartLink() {}  // NOLINT(modernize-use-equals-default)

  void Start();
  std::size_t Read(std::span<std::uint8_t> buffer) override;
  std::size_t WritableBytes() const override;
  void Write(std::span<const std::uint8_t> bytes) override;
  bool ReceivePending() const;
  std::uint32_t overruns() const { return overruns_; }

  // From USART6_IRQHandler.
  void OnInterrupt();

 private:
  std::array<std::uint8_t, kRingSize> rx_{};
  std::array<std::uint8_t, kRingSize> tx_{};
  std::atomic<std::uint32_t> rx_head_{0};  // written by the interrupt
  std::atomic<std::uint32_t> rx_tail_{0};  // written by the main loop
  std::atomic<std::uint32_t> tx_head_{0};  // written by the main loop
  std::atomic<std::uint32_t> tx_tail_{0};  // written by the interrupt
  std::uint32_t overruns_ = 0;
};

UartLink& Link();

}  // namespace cyclops::fw::opencr

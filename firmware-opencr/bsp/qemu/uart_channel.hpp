#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "cyclops/fw/hal/byte_channel.hpp"

namespace cyclops::fw::qemu {

// The link on CMSDK UART0, polled: QEMU's model holds one received byte and stops accepting
// more until it is read (no loss, only delay), and takes a transmitted byte whenever TX is not
// full. A software ring stands in for the transmit DMA the OpenCR uses.
class UartChannel final : public hal::ByteChannel {
 public:
  static constexpr std::size_t kTxRingSize = 1024;

  UartChannel();
  std::size_t Read(std::span<std::uint8_t> buffer) override;
  std::size_t WritableBytes() const override { return kTxRingSize - tx_size_; }
  void Write(std::span<const std::uint8_t> bytes) override;
  // Moves queued bytes into the UART as far as it takes them; call from the main loop.
  void Flush();
  bool ReceivePending() const;

 private:
  std::array<std::uint8_t, kTxRingSize> tx_{};
  std::size_t tx_head_ = 0;
  std::size_t tx_size_ = 0;
};

}  // namespace cyclops::fw::qemu

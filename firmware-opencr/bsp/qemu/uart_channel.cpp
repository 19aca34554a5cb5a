#include "uart_channel.hpp"

#include "cmsdk.hpp"

namespace cyclops::fw::qemu {

UartChannel::UartChannel() {
  uart0().bauddiv = 16;  // QEMU ignores the rate but logs a guest error below 16
  uart0().ctrl = 0x3;
}

bool UartChannel::ReceivePending() const {
  return (uart0().state & 0x2u) != 0;
}

std::size_t UartChannel::Read(std::span<std::uint8_t> buffer) {
  std::size_t n = 0;
  while (n < buffer.size() && ReceivePending()) {
    buffer[n++] = static_cast<std::uint8_t>(uart0().data);
  }
  return n;
}

void UartChannel::Write(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    if (tx_size_ == kTxRingSize) {
      break;  // the core never writes more than WritableBytes()
    }
    tx_[(tx_head_ + tx_size_) % kTxRingSize] = b;
    ++tx_size_;
  }
  Flush();
}

void UartChannel::Flush() {
  while (tx_size_ > 0 && (uart0().state & 0x1u) == 0) {
    uart0().data = tx_[tx_head_];
    tx_head_ = (tx_head_ + 1) % kTxRingSize;
    --tx_size_;
  }
}

}  // namespace cyclops::fw::qemu

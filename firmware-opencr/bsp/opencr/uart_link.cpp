#include "uart_link.hpp"

#include "board.hpp"
#include "stm32f746.hpp"
#include "system.hpp"

namespace cyclops::fw::opencr {
namespace {

constexpr std::uint32_t kMask = UartLink::kRingSize - 1;
constexpr std::uint32_t kCr1Ue = 1u << 0;
constexpr std::uint32_t kCr1Re = 1u << 2;
constexpr std::uint32_t kCr1Te = 1u << 3;
constexpr std::uint32_t kCr1RxneIe = 1u << 5;
constexpr std::uint32_t kCr1TxeIe = 1u << 7;
constexpr std::uint32_t kIsrOre = 1u << 3;
constexpr std::uint32_t kIsrRxne = 1u << 5;
constexpr std::uint32_t kIsrTxe = 1u << 7;

}  // namespace

UartLink& Link() {
  static UartLink link;
  return link;
}

void UartLink::Start() {
  stm32::rcc_regs().apb2enr |= stm32::rcc::kApb2Usart6;
  EnableGpioPort('C');
  ConfigureAlternate('C', 6, 8);  // TX, Arduino D1
  ConfigureAlternate('C', 7, 8);  // RX, Arduino D0
  stm32::Usart& u = stm32::usart6();
  u.cr1 = 0;
  u.brr = board::kLinkBrr;
  u.cr1 = kCr1Re | kCr1Te | kCr1RxneIe | kCr1Ue;
  EnableIrq(stm32::irq::kUsart6, 5);
}

bool UartLink::ReceivePending() const {
  return rx_head_.load(std::memory_order_acquire) != rx_tail_.load(std::memory_order_relaxed);
}

std::size_t UartLink::Read(std::span<std::uint8_t> buffer) {
  const std::uint32_t head = rx_head_.load(std::memory_order_acquire);
  std::uint32_t tail = rx_tail_.load(std::memory_order_relaxed);
  std::size_t n = 0;
  while (n < buffer.size() && tail != head) {
    buffer[n++] = rx_[tail & kMask];
    ++tail;
  }
  rx_tail_.store(tail, std::memory_order_release);
  return n;
}

std::size_t UartLink::WritableBytes() const {
  return kRingSize -
         (tx_head_.load(std::memory_order_relaxed) - tx_tail_.load(std::memory_order_acquire));
}

void UartLink::Write(std::span<const std::uint8_t> bytes) {
  std::uint32_t head = tx_head_.load(std::memory_order_relaxed);
  for (const std::uint8_t b : bytes) {
    tx_[head & kMask] = b;
    ++head;
  }
  tx_head_.store(head, std::memory_order_release);
  stm32::usart6().cr1 |= kCr1TxeIe;  // the interrupt drains the ring
}

void UartLink::OnInterrupt() {
  stm32::Usart& u = stm32::usart6();
  const std::uint32_t isr = u.isr;
  if ((isr & kIsrOre) != 0) {
    // F7: overrun must be cleared through ICR, or RXNE/ORE keep interrupting (RM0385 §34.8.8).
    u.icr = kIsrOre;
    ++overruns_;
  }
  if ((isr & kIsrRxne) != 0) {
    const auto byte = static_cast<std::uint8_t>(u.rdr);
    const std::uint32_t head = rx_head_.load(std::memory_order_relaxed);
    if (head - rx_tail_.load(std::memory_order_acquire) < kRingSize) {
      rx_[head & kMask] = byte;
      rx_head_.store(head + 1, std::memory_order_release);
    } else {
      ++overruns_;  // the main loop fell behind; the frame decoder will see the gap
    }
  }
  if ((isr & kIsrTxe) != 0 && (u.cr1 & kCr1TxeIe) != 0) {
    const std::uint32_t tail = tx_tail_.load(std::memory_order_relaxed);
    if (tail == tx_head_.load(std::memory_order_acquire)) {
      u.cr1 &= ~kCr1TxeIe;
    } else {
      u.tdr = tx_[tail & kMask];
      tx_tail_.store(tail + 1, std::memory_order_release);
    }
  }
}

}  // namespace cyclops::fw::opencr

extern "C" void USART6_IRQHandler() {
  cyclops::fw::opencr::Link().OnInterrupt();
}

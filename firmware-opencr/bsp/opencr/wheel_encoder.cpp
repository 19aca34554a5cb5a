#include "wheel_encoder.hpp"

#include "../cortex_m/cortex_m.hpp"
#include "board.hpp"
#include "stm32f746.hpp"
#include "system.hpp"

namespace cyclops::fw::opencr {
namespace {
ExtiWheelEncoder* g_encoder = nullptr;
}

ExtiWheelEncoder& Encoder(const MicrosClock& clock) {
  static ExtiWheelEncoder encoder(clock);
  g_encoder = &encoder;
  return encoder;
}

void ExtiWheelEncoder::Start() {
  EnableGpioPort(board::kEncoderAPort);
  EnableGpioPort(board::kEncoderBPort);
  ConfigureInput(board::kEncoderAPort, board::kEncoderAPin, true);
  ConfigureInput(board::kEncoderBPort, board::kEncoderBPin, true);
  stm32::rcc_regs().apb2enr |= stm32::rcc::kApb2Syscfg;
  // EXTI line 4 from port B: EXTICR2, bits [3:0] (RM0385 §7.2.4).
  stm32::syscfg().exticr[1] = (stm32::syscfg().exticr[1] & ~0xFu) | 0x1u;
  const std::uint32_t line = 1u << board::kEncoderAPin;
  stm32::exti().rtsr |= line;
  stm32::exti().ftsr |= line;
  stm32::exti().pr = line;
  stm32::exti().imr |= line;
  EnableIrq(stm32::irq::kExti4, 2);  // above the UART: an edge's timestamp is the measurement
}

void ExtiWheelEncoder::OnEdge() {
  const std::uint32_t now = MicrosClock::Now32();
  stm32::exti().pr = 1u << board::kEncoderAPin;
  const bool a = ReadPin(board::kEncoderAPort, board::kEncoderAPin);
  const bool b = ReadPin(board::kEncoderBPort, board::kEncoderBPin);
  count_ = count_ + (a != b ? 1 : -1);
  last_edge_us32_ = now;
  any_edge_ = true;
}

hal::EncoderReading ExtiWheelEncoder::Read() const {
  std::int32_t count = 0;
  std::uint32_t edge32 = 0;
  bool any = false;
  {
    const cortex_m::CriticalSection lock;
    count = count_;
    edge32 = last_edge_us32_;
    any = any_edge_;
  }
  if (!any) {
    return {};
  }
  // The edge is recent (well within a 32-bit wrap), so its age in 32 bits places it in 64.
  const std::uint64_t now = clock_.NowUs();
  const std::uint32_t age = MicrosClock::Now32() - edge32;
  return {count, now > age ? now - age : 0};
}

}  // namespace cyclops::fw::opencr

extern "C" void EXTI4_IRQHandler() {
  if (cyclops::fw::opencr::g_encoder != nullptr) {
    cyclops::fw::opencr::g_encoder->OnEdge();
  } else {
    cyclops::fw::opencr::stm32::exti().pr = 1u << 4;
  }
}

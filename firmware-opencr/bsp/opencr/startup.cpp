// OpenCR (STM32F746) vector table and reset. The reset handler must work both from a real
// reset and from the ROBOTIS bootloader's jump, which leaves interrupts enabled, SysTick
// possibly running and VTOR pointing at its own table (reference §3.2): so it masks and clears
// everything before anything else. A fault puts the ESC at neutral and resets the MCU; the
// next Hello reports the cause.

#include <cstdint>

#include "../cortex_m/cortex_m.hpp"
#include "../cortex_m/runtime.hpp"
#include "stm32f746.hpp"

extern "C" {
extern std::uint32_t _estack[];
void Reset_Handler();
void SysTick_Handler();
void EXTI4_IRQHandler();
void USART6_IRQHandler();
}

namespace {

namespace cm = cyclops::fw::cortex_m;
namespace stm32 = cyclops::fw::opencr::stm32;

[[noreturn]] void FaultHandler() {
  cm::DisableInterrupts();
  stm32::tim9().ccr[1] = 1500;  // ESC to neutral, should the reset take a moment
  cm::DataSyncBarrier();
  cm::scb().aircr = (0x05FAu << 16) | (1u << 2);  // SYSRESETREQ
  for (;;) {
  }
}

using Handler = void (*)();

struct VectorTable {
  std::uint32_t* initial_stack;
  Handler handlers[15 + stm32::irq::kCount];
};

constexpr VectorTable MakeVectorTable() {
  VectorTable t{};
  t.initial_stack = _estack;
  for (Handler& h : t.handlers) {
    h = FaultHandler;  // faults and any interrupt nobody enabled
  }
  t.handlers[0] = Reset_Handler;
  t.handlers[14] = SysTick_Handler;
  t.handlers[15 + stm32::irq::kExti4] = EXTI4_IRQHandler;
  t.handlers[15 + stm32::irq::kUsart6] = USART6_IRQHandler;
  return t;
}

}  // namespace

// VTOR needs the table aligned to a power of two >= its size (114 words -> 512 bytes).
extern "C" __attribute__((section(".isr_vector"), used, aligned(512)))
const VectorTable kVectorTable = MakeVectorTable();

// Only wakes the main loop from WFI once a millisecond; the loop looks at the clock itself.
extern "C" void SysTick_Handler() {}

extern "C" void Reset_Handler() {
  cm::DisableInterrupts();
  cm::systick().csr = 0;
  for (int i = 0; i < 8; ++i) {
    cm::nvic().icer[i] = 0xFFFFFFFFu;
    cm::nvic().icpr[i] = 0xFFFFFFFFu;
  }
  cm::scb().vtor = reinterpret_cast<std::uint32_t>(&kVectorTable);
  cm::DataSyncBarrier();
  cm::InstructionSyncBarrier();
  cm::scb().shcsr |= (1u << 16) | (1u << 17) | (1u << 18);  // MemManage, BusFault, UsageFault
  cm::EnableFpu();
  cm::StartRuntime();
}

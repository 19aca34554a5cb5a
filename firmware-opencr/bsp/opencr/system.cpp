#include "system.hpp"

#include "../cortex_m/cortex_m.hpp"
#include "board.hpp"
#include "stm32f746.hpp"

namespace cyclops::fw::opencr {
namespace {

using namespace stm32;  // NOLINT(google-build-using-namespace): register names read better bare

void WaitFor(Reg& reg, std::uint32_t mask) {
  while ((reg & mask) == 0) {
  }
}

}  // namespace

void ConfigureSystemClock() {
  Rcc& r = rcc_regs();
  // HSE on (the OpenCR's 25 MHz crystal).
  r.cr |= rcc::kCrHseOn;
  WaitFor(r.cr, rcc::kCrHseRdy);
  // Voltage scale 1 and over-drive (RM0385 §4.1.4): required above 180 MHz.
  r.apb1enr |= rcc::kApb1Pwr;
  pwr().cr1 |= 0x3u << 14;
  // PLL from the HSE: M 25, N 432, P 2 (encoded 0), Q 9.
  r.cr &= ~rcc::kCrPllOn;
  r.pllcfgr = board::kPllM | (board::kPllN << 6) | (((board::kPllP / 2) - 1) << 16) |
              rcc::kPllSrcHse | (board::kPllQ << 24);
  r.cr |= rcc::kCrPllOn;
  pwr().cr1 |= 1u << 16;  // ODEN
  WaitFor(pwr().csr1, 1u << 16);
  pwr().cr1 |= 1u << 17;  // ODSWEN
  WaitFor(pwr().csr1, 1u << 17);
  WaitFor(r.cr, rcc::kCrPllRdy);
  // Wait states before the clock rises (RM0385 Table 7: 7 WS at 216 MHz, 2.7-3.6 V).
  flash_regs().acr = board::kFlashWaitStates | (1u << 8) | (1u << 9);
  while ((flash_regs().acr & 0xFu) != board::kFlashWaitStates) {
  }
  r.cfgr =
      (r.cfgr & ~(0x7u << 10 | 0x7u << 13 | 0xFu << 4)) | rcc::kCfgrPpre1Div4 | rcc::kCfgrPpre2Div2;
  r.cfgr = (r.cfgr & ~rcc::kCfgrSwMask) | rcc::kCfgrSwPll;
  while ((r.cfgr & (0x3u << 2)) != rcc::kCfgrSwsPll) {
  }
  // Instruction cache on (ARMv7-M B2.2.7: invalidate, then enable CCR.IC).
  cortex_m::DataSyncBarrier();
  *reinterpret_cast<volatile std::uint32_t*>(0xE000EF50u) = 0;  // ICIALLU
  cortex_m::DataSyncBarrier();
  cortex_m::InstructionSyncBarrier();
  cortex_m::scb().ccr |= 1u << 17;
  cortex_m::DataSyncBarrier();
  cortex_m::InstructionSyncBarrier();
}

cyclops_link_ResetCause ReadAndClearResetCause() {
  const std::uint32_t csr = rcc_regs().csr;
  rcc_regs().csr |= rcc::kCsrRmvf;
  // Most specific first: a watchdog or software reset also shows as a pin reset.
  if ((csr & rcc::kCsrIwdgRst) != 0) {
    return cyclops_link_ResetCause_RESET_CAUSE_INDEPENDENT_WATCHDOG;
  }
  if ((csr & rcc::kCsrWwdgRst) != 0) {
    return cyclops_link_ResetCause_RESET_CAUSE_WINDOW_WATCHDOG;
  }
  if ((csr & rcc::kCsrSftRst) != 0) {
    return cyclops_link_ResetCause_RESET_CAUSE_SOFTWARE;
  }
  if ((csr & rcc::kCsrLpwrRst) != 0) {
    return cyclops_link_ResetCause_RESET_CAUSE_LOW_POWER;
  }
  if ((csr & rcc::kCsrPorRst) != 0) {
    return cyclops_link_ResetCause_RESET_CAUSE_POWER_ON;
  }
  if ((csr & rcc::kCsrBorRst) != 0) {
    return cyclops_link_ResetCause_RESET_CAUSE_BROWN_OUT;
  }
  if ((csr & rcc::kCsrPinRst) != 0) {
    return cyclops_link_ResetCause_RESET_CAUSE_PIN;
  }
  return cyclops_link_ResetCause_RESET_CAUSE_UNKNOWN;
}

void EnableGpioPort(char port) {
  rcc_regs().ahb1enr |= 1u << static_cast<std::uint32_t>(port - 'A');
  cortex_m::DataSyncBarrier();
}

void ConfigureAlternate(char port, int pin, int af) {
  Gpio& g = gpio(port);
  const auto p = static_cast<std::uint32_t>(pin);
  g.afr[p / 8] =
      (g.afr[p / 8] & ~(0xFu << (4 * (p % 8)))) | (static_cast<std::uint32_t>(af) << (4 * (p % 8)));
  g.ospeedr |= 0x2u << (2 * p);  // high speed: edges clean at 921600 baud
  g.moder = (g.moder & ~(0x3u << (2 * p))) | (0x2u << (2 * p));
}

void ConfigureOutput(char port, int pin) {
  Gpio& g = gpio(port);
  const auto p = static_cast<std::uint32_t>(pin);
  g.moder = (g.moder & ~(0x3u << (2 * p))) | (0x1u << (2 * p));
}

void ConfigureInput(char port, int pin, bool pull_up) {
  Gpio& g = gpio(port);
  const auto p = static_cast<std::uint32_t>(pin);
  g.moder &= ~(0x3u << (2 * p));
  g.pupdr = (g.pupdr & ~(0x3u << (2 * p))) | ((pull_up ? 0x1u : 0x0u) << (2 * p));
}

void WritePin(char port, int pin, bool high) {
  gpio(port).bsrr = 1u << (static_cast<std::uint32_t>(pin) + (high ? 0u : 16u));
}

bool ReadPin(char port, int pin) {
  return (gpio(port).idr & (1u << static_cast<std::uint32_t>(pin))) != 0;
}

void EnableIrq(int irq, int priority) {
  const auto n = static_cast<std::uint32_t>(irq);
  cortex_m::nvic().ipr[n] = static_cast<std::uint8_t>(priority << 4);  // 4 priority bits
  cortex_m::nvic().iser[n / 32] = 1u << (n % 32);
}

}  // namespace cyclops::fw::opencr

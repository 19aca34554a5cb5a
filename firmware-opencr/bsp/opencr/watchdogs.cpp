#include "watchdogs.hpp"

#include "board.hpp"
#include "stm32f746.hpp"

namespace cyclops::fw::opencr {

IndependentWatchdog::IndependentWatchdog(unsigned timeout_ms) {
  stm32::Iwdg& w = stm32::iwdg();
  w.kr = 0xCCCC;  // start (it also starts the LSI)
  w.kr = 0x5555;  // unlock PR and RLR
  w.pr = 3;       // /32: 32 kHz LSI -> 1 kHz
  w.rlr = timeout_ms > 4095 ? 4095 : timeout_ms;
  while (w.sr != 0) {
  }
  w.kr = 0xAAAA;
}

void IndependentWatchdog::Kick() {
  stm32::iwdg().kr = 0xAAAA;
}

WatchdogFeed IndependentWatchdog::Feed() {
  return {&stm32::iwdg().kr, 0xAAAA};
}

WindowWatchdog::WindowWatchdog() {
  stm32::rcc_regs().apb1enr |= stm32::rcc::kApb1Wwdg;
  stm32::wwdg().cfr = 0x7Fu | (0x3u << 7);  // window 0x7F (open), timer base /8
  stm32::wwdg().cr = 0x80u | 0x7Fu;         // enable with the counter at its top
}

void WindowWatchdog::Kick() {
  stm32::wwdg().cr = 0x7Fu;
}

WatchdogFeed WindowWatchdog::Feed() {
  return {&stm32::wwdg().cr, 0x7Fu};
}

}  // namespace cyclops::fw::opencr

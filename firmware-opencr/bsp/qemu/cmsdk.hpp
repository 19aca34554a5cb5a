#pragma once

// The CMSDK APB peripherals of QEMU's mps2-an500 that the firmware uses (ARM DDI 0479C,
// "Cortex-M System Design Kit Technical Reference Manual"): UART (4.3), timer (4.2),
// watchdog (4.4). The board clocks them at 25 MHz.

#include <cstddef>
#include <cstdint>

namespace cyclops::fw::qemu {

inline constexpr std::uint32_t kSysClockHz = 25'000'000;

struct CmsdkUart {  // 4.3, UART0 at 0x40004000
  volatile std::uint32_t data;
  volatile std::uint32_t state;  // b0 TX full, b1 RX full
  volatile std::uint32_t ctrl;   // b0 TX enable, b1 RX enable
  volatile std::uint32_t intstatus;
  volatile std::uint32_t bauddiv;  // >= 16
};
static_assert(offsetof(CmsdkUart, bauddiv) == 0x10);

struct CmsdkTimer {             // 4.2, TIMER0 at 0x40000000: 32-bit down counter
  volatile std::uint32_t ctrl;  // b0 enable
  volatile std::uint32_t value;
  volatile std::uint32_t reload;
  volatile std::uint32_t intstatus;
};

struct CmsdkWatchdog {  // 4.4, at 0x40008000
  volatile std::uint32_t load;
  volatile std::uint32_t value;
  volatile std::uint32_t control;  // b0 interrupt enable, b1 reset enable
  volatile std::uint32_t intclr;
  volatile std::uint32_t ris;
  volatile std::uint32_t mis;
  std::uint32_t reserved[(0xC00 - 0x18) / 4];
  volatile std::uint32_t lock;  // 0xC00: write 0x1ACCE551 to unlock
};
static_assert(offsetof(CmsdkWatchdog, lock) == 0xC00);

inline CmsdkUart& uart0() {
  return *reinterpret_cast<CmsdkUart*>(0x40004000u);
}
inline CmsdkTimer& timer0() {
  return *reinterpret_cast<CmsdkTimer*>(0x40000000u);
}
inline CmsdkWatchdog& watchdog() {
  return *reinterpret_cast<CmsdkWatchdog*>(0x40008000u);
}

}  // namespace cyclops::fw::qemu

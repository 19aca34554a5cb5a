#pragma once

// The STM32F746 registers the OpenCR firmware uses, hand-written from the reference manual
// RM0385 (Rev 8) because Debian ships no CMSIS or STM32 device headers. Each block cites its
// register-map section; offsets are checked at compile time against the manual's tables.

#include <cstddef>
#include <cstdint>

namespace cyclops::fw::opencr::stm32 {

using Reg = volatile std::uint32_t;

// RM0385 §5.3.30 RCC register map. Base 0x40023800.
struct Rcc {
  Reg cr;         // 0x00
  Reg pllcfgr;    // 0x04
  Reg cfgr;       // 0x08
  Reg cir;        // 0x0C
  Reg ahb1rstr;   // 0x10
  Reg ahb2rstr;   // 0x14
  Reg ahb3rstr;   // 0x18
  Reg reserved0;  // 0x1C
  Reg apb1rstr;   // 0x20
  Reg apb2rstr;   // 0x24
  Reg reserved1[2];
  Reg ahb1enr;  // 0x30
  Reg ahb2enr;  // 0x34
  Reg ahb3enr;  // 0x38
  Reg reserved2;
  Reg apb1enr;  // 0x40
  Reg apb2enr;  // 0x44
  Reg reserved3[2];
  Reg ahb1lpenr;  // 0x50
  Reg ahb2lpenr;
  Reg ahb3lpenr;
  Reg reserved4;
  Reg apb1lpenr;  // 0x60
  Reg apb2lpenr;
  Reg reserved5[2];
  Reg bdcr;  // 0x70
  Reg csr;   // 0x74
  Reg reserved6[2];
  Reg sscgr;  // 0x80
  Reg plli2scfgr;
  Reg pllsaicfgr;
  Reg dckcfgr1;  // 0x8C
  Reg dckcfgr2;  // 0x90
};
static_assert(offsetof(Rcc, ahb1enr) == 0x30 && offsetof(Rcc, apb1enr) == 0x40 &&
              offsetof(Rcc, apb2enr) == 0x44 && offsetof(Rcc, csr) == 0x74 &&
              offsetof(Rcc, dckcfgr2) == 0x90);

namespace rcc {
inline constexpr std::uint32_t kCrHseOn = 1u << 16;
inline constexpr std::uint32_t kCrHseRdy = 1u << 17;
inline constexpr std::uint32_t kCrPllOn = 1u << 24;
inline constexpr std::uint32_t kCrPllRdy = 1u << 25;
inline constexpr std::uint32_t kPllSrcHse = 1u << 22;
inline constexpr std::uint32_t kCfgrSwMask = 0x3u;
inline constexpr std::uint32_t kCfgrSwPll = 0x2u;
inline constexpr std::uint32_t kCfgrSwsPll = 0x2u << 2;
inline constexpr std::uint32_t kCfgrPpre1Div4 = 0x5u << 10;
inline constexpr std::uint32_t kCfgrPpre2Div2 = 0x4u << 13;
// AHB1ENR: GPIOA..GPIOI are bits 0..8.
inline constexpr std::uint32_t kApb1Tim2 = 1u << 0;
inline constexpr std::uint32_t kApb1Tim5 = 1u << 3;
inline constexpr std::uint32_t kApb1Wwdg = 1u << 11;
inline constexpr std::uint32_t kApb1Pwr = 1u << 28;
inline constexpr std::uint32_t kApb2Usart6 = 1u << 5;
inline constexpr std::uint32_t kApb2Syscfg = 1u << 14;
inline constexpr std::uint32_t kApb2Tim9 = 1u << 16;
// CSR reset flags, §5.3.21.
inline constexpr std::uint32_t kCsrLsiOn = 1u << 0;
inline constexpr std::uint32_t kCsrLsiRdy = 1u << 1;
inline constexpr std::uint32_t kCsrRmvf = 1u << 24;
inline constexpr std::uint32_t kCsrBorRst = 1u << 25;
inline constexpr std::uint32_t kCsrPinRst = 1u << 26;
inline constexpr std::uint32_t kCsrPorRst = 1u << 27;
inline constexpr std::uint32_t kCsrSftRst = 1u << 28;
inline constexpr std::uint32_t kCsrIwdgRst = 1u << 29;
inline constexpr std::uint32_t kCsrWwdgRst = 1u << 30;
inline constexpr std::uint32_t kCsrLpwrRst = 1u << 31;
}  // namespace rcc

// RM0385 §4.4.5 PWR register map. Base 0x40007000.
struct Pwr {
  Reg cr1;   // 0x00: VOS [15:14], ODEN b16, ODSWEN b17
  Reg csr1;  // 0x04: ODRDY b16, ODSWRDY b17
  Reg cr2;
  Reg csr2;
};

// RM0385 §3.7.9 FLASH register map. Base 0x40023C00.
struct Flash {
  Reg acr;      // 0x00: LATENCY [3:0], PRFTEN b8, ARTEN b9
  Reg keyr;     // 0x04
  Reg optkeyr;  // 0x08
  Reg sr;       // 0x0C: EOP b0, OPERR b1, WRPERR b4, PGAERR b5, PGPERR b6, ERSERR b7, BSY b16
  Reg cr;       // 0x10: PG b0, SER b1, SNB [6:3], PSIZE [9:8], STRT b16, LOCK b31
  Reg optcr;
  Reg optcr1;
};
static_assert(offsetof(Flash, cr) == 0x10);

namespace flash {
inline constexpr std::uint32_t kKey1 = 0x45670123u;
inline constexpr std::uint32_t kKey2 = 0xCDEF89ABu;
inline constexpr std::uint32_t kSrBsy = 1u << 16;
inline constexpr std::uint32_t kSrErrors = 0xF2u;  // OPERR, WRPERR, PGAERR, PGPERR, ERSERR
inline constexpr std::uint32_t kCrPg = 1u << 0;
inline constexpr std::uint32_t kCrSer = 1u << 1;
inline constexpr std::uint32_t kCrPsize32 = 0x2u << 8;
inline constexpr std::uint32_t kCrStrt = 1u << 16;
inline constexpr std::uint32_t kCrLock = 1u << 31;
constexpr std::uint32_t CrSnb(std::uint32_t sector) {
  return sector << 3;
}
}  // namespace flash

// RM0385 §6.4.11 GPIO register map. GPIOA at 0x40020000, each port 0x400 further.
struct Gpio {
  Reg moder;    // 0x00: 2 bits per pin, 00 input, 01 output, 10 alternate
  Reg otyper;   // 0x04
  Reg ospeedr;  // 0x08
  Reg pupdr;    // 0x0C
  Reg idr;      // 0x10
  Reg odr;      // 0x14
  Reg bsrr;     // 0x18: set in [15:0], reset in [31:16]
  Reg lckr;     // 0x1C
  Reg afr[2];   // 0x20, 0x24: 4 bits per pin
};
static_assert(offsetof(Gpio, bsrr) == 0x18 && offsetof(Gpio, afr) == 0x20);

// RM0385 §23.4.21 (TIM2..TIM5) and §24.4.13 (TIM9..TIM14): one layout, unused registers
// reserved on the smaller timers.
struct Tim {
  Reg cr1;     // 0x00: CEN b0, ARPE b7
  Reg cr2;     // 0x04
  Reg smcr;    // 0x08
  Reg dier;    // 0x0C
  Reg sr;      // 0x10
  Reg egr;     // 0x14: UG b0
  Reg ccmr1;   // 0x18
  Reg ccmr2;   // 0x1C
  Reg ccer;    // 0x20
  Reg cnt;     // 0x24
  Reg psc;     // 0x28
  Reg arr;     // 0x2C
  Reg rcr;     // 0x30
  Reg ccr[4];  // 0x34..0x40
};
static_assert(offsetof(Tim, ccmr1) == 0x18 && offsetof(Tim, cnt) == 0x24 &&
              offsetof(Tim, ccr) == 0x34);

// RM0385 §34.8.15 USART register map (the F7 layout: ISR/ICR, RDR/TDR). USART6 at 0x40011400.
struct Usart {
  Reg cr1;   // 0x00: UE b0, RE b2, TE b3, RXNEIE b5, TXEIE b7
  Reg cr2;   // 0x04
  Reg cr3;   // 0x08
  Reg brr;   // 0x0C
  Reg gtpr;  // 0x10
  Reg rtor;  // 0x14
  Reg rqr;   // 0x18
  Reg isr;   // 0x1C: FE b1, NF b2, ORE b3, RXNE b5, TC b6, TXE b7
  Reg icr;   // 0x20: write 1 to clear: PECF b0, FECF b1, NCF b2, ORECF b3
  Reg rdr;   // 0x24
  Reg tdr;   // 0x28
};
static_assert(offsetof(Usart, isr) == 0x1C && offsetof(Usart, tdr) == 0x28);

// RM0385 §27.4.6 IWDG register map. Base 0x40003000.
struct Iwdg {
  Reg kr;    // 0x00: 0xCCCC start, 0xAAAA reload, 0x5555 unlock PR/RLR
  Reg pr;    // 0x04
  Reg rlr;   // 0x08
  Reg sr;    // 0x0C: PVU b0, RVU b1
  Reg winr;  // 0x10
};

// RM0385 §28.4.4 WWDG register map. Base 0x40002C00.
struct Wwdg {
  Reg cr;   // 0x00: T [6:0], WDGA b7
  Reg cfr;  // 0x04: W [6:0], WDGTB [8:7], EWI b9
  Reg sr;   // 0x08
};

// RM0385 §11.9.7 EXTI register map. Base 0x40013C00.
struct Exti {
  Reg imr;    // 0x00
  Reg emr;    // 0x04
  Reg rtsr;   // 0x08
  Reg ftsr;   // 0x0C
  Reg swier;  // 0x10
  Reg pr;     // 0x14: write 1 to clear
};

// RM0385 §7.2.8 SYSCFG register map. Base 0x40013800.
struct Syscfg {
  Reg memrmp;     // 0x00
  Reg pmc;        // 0x04
  Reg exticr[4];  // 0x08..0x14: 4 bits per EXTI line, the port (0 A, 1 B, ...)
  Reg reserved[2];
  Reg cmpcr;  // 0x20
};
static_assert(offsetof(Syscfg, exticr) == 0x08 && offsetof(Syscfg, cmpcr) == 0x20);

inline Rcc& rcc_regs() {
  return *reinterpret_cast<Rcc*>(0x40023800u);
}
inline Pwr& pwr() {
  return *reinterpret_cast<Pwr*>(0x40007000u);
}
inline Flash& flash_regs() {
  return *reinterpret_cast<Flash*>(0x40023C00u);
}
inline Gpio& gpio(char port) {
  return *reinterpret_cast<Gpio*>(0x40020000u + 0x400u * static_cast<std::uint32_t>(port - 'A'));
}
inline Tim& tim2() {
  return *reinterpret_cast<Tim*>(0x40000000u);
}
inline Tim& tim5() {
  return *reinterpret_cast<Tim*>(0x40000C00u);
}
inline Tim& tim9() {
  return *reinterpret_cast<Tim*>(0x40014000u);
}
inline Usart& usart6() {
  return *reinterpret_cast<Usart*>(0x40011400u);
}
inline Iwdg& iwdg() {
  return *reinterpret_cast<Iwdg*>(0x40003000u);
}
inline Wwdg& wwdg() {
  return *reinterpret_cast<Wwdg*>(0x40002C00u);
}
inline Exti& exti() {
  return *reinterpret_cast<Exti*>(0x40013C00u);
}
inline Syscfg& syscfg() {
  return *reinterpret_cast<Syscfg*>(0x40013800u);
}

// RM0385 Table 40 (vector table) positions of the interrupts the firmware enables.
namespace irq {
inline constexpr int kExti4 = 10;
inline constexpr int kUsart6 = 71;
inline constexpr int kCount = 98;
}  // namespace irq

}  // namespace cyclops::fw::opencr::stm32

#pragma once

// ARMv7-M core registers and intrinsics shared by the Cortex-M7 boards (OpenCR's STM32F746 and
// QEMU's mps2-an500). Addresses from the ARMv7-M Architecture Reference Manual (ARM DDI 0403E),
// chapter B3 "System Address Map".

#include <cstddef>
#include <cstdint>

namespace cyclops::fw::cortex_m {

struct Scb {  // System Control Block, B3.2.2, at 0xE000ED00
  volatile std::uint32_t cpuid;
  volatile std::uint32_t icsr;
  volatile std::uint32_t vtor;
  volatile std::uint32_t aircr;
  volatile std::uint32_t scr;
  volatile std::uint32_t ccr;
  volatile std::uint8_t shpr[12];
  volatile std::uint32_t shcsr;
  volatile std::uint32_t cfsr;
  volatile std::uint32_t hfsr;
  volatile std::uint32_t dfsr;
  volatile std::uint32_t mmfar;
  volatile std::uint32_t bfar;
  volatile std::uint32_t afsr;
};
static_assert(offsetof(Scb, vtor) == 0x08 && offsetof(Scb, ccr) == 0x14 &&
              offsetof(Scb, cfsr) == 0x28 && offsetof(Scb, bfar) == 0x38);

struct SysTick {  // B3.3.2, at 0xE000E010
  volatile std::uint32_t csr;
  volatile std::uint32_t rvr;
  volatile std::uint32_t cvr;
  volatile std::uint32_t calib;
};

struct Nvic {  // B3.4.3, at 0xE000E100
  volatile std::uint32_t iser[16];
  std::uint32_t reserved0[16];
  volatile std::uint32_t icer[16];
  std::uint32_t reserved1[16];
  volatile std::uint32_t ispr[16];
  std::uint32_t reserved2[16];
  volatile std::uint32_t icpr[16];
  std::uint32_t reserved3[16];
  volatile std::uint32_t iabr[16];
  std::uint32_t reserved4[48];
  volatile std::uint8_t ipr[496];
};
static_assert(offsetof(Nvic, icer) == 0x80 && offsetof(Nvic, icpr) == 0x180 &&
              offsetof(Nvic, ipr) == 0x300);

inline Scb& scb() {
  return *reinterpret_cast<Scb*>(0xE000ED00u);
}
inline SysTick& systick() {
  return *reinterpret_cast<SysTick*>(0xE000E010u);
}
inline Nvic& nvic() {
  return *reinterpret_cast<Nvic*>(0xE000E100u);
}
// Coprocessor Access Control Register, B3.2.20.
inline volatile std::uint32_t& cpacr() {
  return *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
}

inline void DisableInterrupts() {
  asm volatile("cpsid i" ::: "memory");
}
inline void EnableInterrupts() {
  asm volatile("cpsie i" ::: "memory");
}
inline void WaitForInterrupt() {
  asm volatile("wfi");
}
inline void DataSyncBarrier() {
  asm volatile("dsb" ::: "memory");
}
inline void InstructionSyncBarrier() {
  asm volatile("isb" ::: "memory");
}

inline std::uint32_t SavePrimask() {
  std::uint32_t primask = 0;
  asm volatile("mrs %0, primask" : "=r"(primask));
  return primask;
}
inline void RestorePrimask(std::uint32_t primask) {
  asm volatile("msr primask, %0" ::"r"(primask) : "memory");
}

// Interrupts off for the lifetime of the guard, restored (not blindly enabled) after.
class CriticalSection {
 public:
  CriticalSection() : primask_(SavePrimask()) { DisableInterrupts(); }
  ~CriticalSection() { RestorePrimask(primask_); }
  CriticalSection(const CriticalSection&) = delete;
  CriticalSection& operator=(const CriticalSection&) = delete;

 private:
  std::uint32_t primask_;
};

// CP10 and CP11 full access: the FPU must be on before the first floating-point instruction,
// or it faults (NOCP) - including the compiler's own use of s-registers in startup code.
inline void EnableFpu() {
  cpacr() |= 0xFu << 20;
  DataSyncBarrier();
  InstructionSyncBarrier();
}

}  // namespace cyclops::fw::cortex_m

#include "semihosting.hpp"

#include <cstdint>

namespace cyclops::fw::qemu {
namespace {

// ARM "Semihosting for AArch32 and AArch64", operations SYS_WRITE0 (0x04) and
// SYS_EXIT_EXTENDED (0x20): r0 the operation, r1 the argument, then BKPT 0xAB.
std::uint32_t Call(std::uint32_t operation, const void* argument) {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void Write(const char* text) {
  Call(0x04, text);
}

void WriteUnsigned(unsigned long long value) {
  char digits[21];
  char* p = digits + sizeof digits - 1;
  *p = '\0';
  do {
    *--p = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  Write(p);
}

void Exit(int status) {
  // ADP_Stopped_ApplicationExit and the status.
  const std::uint32_t block[2] = {0x20026, static_cast<std::uint32_t>(status)};
  Call(0x20, block);
  for (;;) {
  }
}

}  // namespace cyclops::fw::qemu

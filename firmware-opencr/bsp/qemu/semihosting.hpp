#pragma once

// ARM semihosting (QEMU with -semihosting-config enable=on,target=native): text to QEMU's
// console and an exit status for the emulator process, so an emulated test can pass or fail.

namespace cyclops::fw::qemu {

void Write(const char* text);
void WriteUnsigned(unsigned long long value);
// SYS_EXIT_EXTENDED: QEMU exits with `status`. Never returns.
[[noreturn]] void Exit(int status);

}  // namespace cyclops::fw::qemu

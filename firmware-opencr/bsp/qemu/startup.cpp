// mps2-an500 vector table and reset. QEMU starts the core with VTOR = 0, where -kernel put
// this table; faults end the emulator with a status that names them, so a test fails at once
// instead of hanging until its timeout.

#include <cstdint>

#include "../cortex_m/cortex_m.hpp"
#include "../cortex_m/runtime.hpp"
#include "semihosting.hpp"

extern "C" {
extern std::uint32_t _estack[];
void Reset_Handler();
}

namespace {

using cyclops::fw::qemu::Exit;
using cyclops::fw::qemu::Write;

[[noreturn]] void Fault(const char* name, int status) {
  Write("fault: ");
  Write(name);
  Write("\n");
  Exit(status);
}

void NmiHandler() {
  Fault("NMI", 0xF1);
}
void HardFaultHandler() {
  Fault("HardFault", 0xF2);
}
void MemManageHandler() {
  Fault("MemManage", 0xF3);
}
void BusFaultHandler() {
  Fault("BusFault", 0xF4);
}
void UsageFaultHandler() {
  Fault("UsageFault", 0xF5);
}
void UnexpectedHandler() {
  Fault("unexpected interrupt", 0xF6);
}

using Handler = void (*)();

}  // namespace

// 16 system vectors and the 32 CMSDK interrupts the board wires; none is enabled here.
extern "C" __attribute__((section(".isr_vector"), used)) const Handler kVectorTable[16 + 32] = {
    reinterpret_cast<Handler>(_estack),
    Reset_Handler,
    NmiHandler,
    HardFaultHandler,
    MemManageHandler,
    BusFaultHandler,
    UsageFaultHandler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    UnexpectedHandler,  // SVCall
    UnexpectedHandler,  // DebugMonitor
    nullptr,
    UnexpectedHandler,  // PendSV
    UnexpectedHandler,  // SysTick
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
    UnexpectedHandler,
};

extern "C" void Reset_Handler() {
  namespace cm = cyclops::fw::cortex_m;
  // Usage, bus and memory faults get their own handlers instead of escalating to HardFault.
  cm::scb().shcsr |= (1u << 16) | (1u << 17) | (1u << 18);
  cm::EnableFpu();
  cm::StartRuntime();
}

#pragma once

#include "link.pb.h"

namespace cyclops::fw::opencr {

// Takes the chip from wherever the reset or the ROBOTIS bootloader left it (HSI 16 MHz, maybe
// SysTick running and interrupts on) to 216 MHz from the HSE, with the instruction cache and
// the ART accelerator on. The data cache stays off, so buffers need no cache maintenance.
void ConfigureSystemClock();

// Why the MCU reset (RCC_CSR), then clears the flags so that the next reset reads fresh.
cyclops_link_ResetCause ReadAndClearResetCause();

// Port clocks, and a pin's mode: input, output, or alternate function `af`.
void EnableGpioPort(char port);
void ConfigureAlternate(char port, int pin, int af);
void ConfigureOutput(char port, int pin);
void ConfigureInput(char port, int pin, bool pull_up);
void WritePin(char port, int pin, bool high);
bool ReadPin(char port, int pin);

void EnableIrq(int irq, int priority);

}  // namespace cyclops::fw::opencr

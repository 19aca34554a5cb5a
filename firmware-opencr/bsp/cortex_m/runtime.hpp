#pragma once

namespace cyclops::fw::cortex_m {

// What every image does after its board-specific reset clean-up: copies .data from flash,
// zeroes .bss, runs the static constructors, and calls the app's FirmwareMain(). Never returns.
[[noreturn]] void StartRuntime();

}  // namespace cyclops::fw::cortex_m

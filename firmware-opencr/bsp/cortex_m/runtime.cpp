#include "runtime.hpp"

#include <cstdint>

// Symbols of the linker scripts (bsp/*/ *.ld).
extern "C" {
extern std::uint32_t _sidata[];
extern std::uint32_t _sdata[];
extern std::uint32_t _edata[];
extern std::uint32_t _sbss[];
extern std::uint32_t _ebss[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
// The image's entry point, defined by its app/ composition root.
[[noreturn]] void FirmwareMain();
}

namespace cyclops::fw::cortex_m {

void StartRuntime() {
  // Word loops, not memcpy/memset: nothing is initialised yet, the C library included.
  const std::uint32_t* source = _sidata;
  for (std::uint32_t* p = _sdata; p < _edata; ++p) {
    *p = *source++;
  }
  for (std::uint32_t* p = _sbss; p < _ebss; ++p) {
    *p = 0;
  }
  for (void (**init)() = __init_array_start; init < __init_array_end; ++init) {
    (*init)();
  }
  FirmwareMain();
}

}  // namespace cyclops::fw::cortex_m

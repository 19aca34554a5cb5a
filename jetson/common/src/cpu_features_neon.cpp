#include "cpu_family.hpp"

namespace cyclops::cpu_family {

const char* KernelName(VectorWidth width) {
  return width == VectorWidth::k128 ? "NEON" : nullptr;
}

// NEON (Advanced SIMD) is part of every AArch64 CPU that Linux runs on: nothing to ask.
bool CpuHas(VectorWidth width) {
  return width == VectorWidth::k128;
}

}  // namespace cyclops::cpu_family

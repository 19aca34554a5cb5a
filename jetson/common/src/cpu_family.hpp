#pragma once

// What one CPU family's file (cpu_features_x86.cpp, cpu_features_neon.cpp) tells
// cpu_features.cpp: the build links exactly one.

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::cpu_family {

// The family's kernels of `width` (not kNone), or nullptr where it has none: their name.
const char* KernelName(VectorWidth width);

// Whether this CPU has the instructions of the family's kernels of `width` (not kNone).
bool CpuHas(VectorWidth width);

}  // namespace cyclops::cpu_family

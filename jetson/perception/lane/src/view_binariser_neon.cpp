// The binariser on AArch64: NEON is the baseline there, so the portable loops, built at -O3,
// are already its NEON kernels (GCC vectorises each of them in 128-bit vectors; AArch64 has no
// wider ones to build them for).

#include "view_binariser_kernels.hpp"

namespace cyclops::perception::binarise {

const Kernels* VectorKernels(VectorWidth width) {
  return AtMostCpus(width) == VectorWidth::k128 ? &PortableKernels() : nullptr;
}

}  // namespace cyclops::perception::binarise

#pragma once

// ViewBinariser's kernels: one set of loops (view_binariser_loops.inc), built for the
// build's baseline in view_binariser.cpp and for the CPU family's wider vectors in
// view_binariser_x86.cpp or view_binariser_neon.cpp.

#include <cstddef>
#include <cstdint>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::perception::binarise {

struct Kernels {
  void (*across_five)(const std::uint8_t* p, std::size_t n, std::uint16_t* out);
  void (*across_three)(const std::uint8_t* p, std::size_t n, std::uint16_t* out);
  void (*down_five)(const std::uint16_t* a, const std::uint16_t* b, const std::uint16_t* c,
                    const std::uint16_t* d, const std::uint16_t* e, std::size_t n,
                    std::uint8_t* out);
  void (*down_three)(const std::uint16_t* a, const std::uint16_t* b, const std::uint16_t* c,
                     std::size_t n, std::uint8_t* out);
  void (*differences)(const std::uint16_t* running, std::size_t box, std::size_t n,
                      std::uint16_t* out);
  void (*add_row)(const std::uint16_t* row, std::size_t n, std::uint32_t* sums);
  void (*move_down_and_compare)(const std::uint16_t* enter, const std::uint16_t* leave,
                                const std::uint8_t* blurred, const std::uint8_t* valid,
                                std::int32_t area, std::int32_t t, std::size_t n,
                                std::uint32_t* sums, std::uint8_t* out);
  void (*above_level)(const std::uint8_t* blurred, const std::uint8_t* valid, std::int32_t t,
                      std::size_t n, std::uint8_t* out);
};

// The loops built for the build's baseline.
const Kernels& PortableKernels();

// The family's kernels of the widest width up to `width` that it has and the CPU runs, or
// nullptr where there are none (always for kNone).
const Kernels* VectorKernels(VectorWidth width);

}  // namespace cyclops::perception::binarise

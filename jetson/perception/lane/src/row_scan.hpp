#pragma once

// Sums along the rows of the bird's-eye view. RunningSums is a serial loop that a compiler
// cannot vectorise: many at a time in the CPU family's kernels where the CPU has them
// (row_scan_x86.cpp, row_scan_neon.cpp: a running sum within a vector in shifted adds, then the
// sum so far carried in), one by one elsewhere.

#include <cstddef>
#include <cstdint>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops::perception {

namespace row_scan {

struct Kernels {
  // RunningSums' out[0, k) for some k <= n, returning k: the portable loop does the rest.
  std::size_t (*running_sums)(const std::uint8_t* in, std::size_t n, std::uint16_t* out);
};

// The family's kernels of the widest width up to `width` that it has and the CPU runs, or
// nullptr where there are none (always for kNone).
const Kernels* VectorKernels(VectorWidth width);

}  // namespace row_scan

// out[i] = in[0] + ... + in[i], modulo 2^16: the difference of two is exact wherever the sum
// between them is below 65536. With `vectors` (row_scan::VectorKernels' answer; nullptr: one
// by one), or the widest the CPU runs.
void RunningSums(const std::uint8_t* in, std::size_t n, std::uint16_t* out,
                 const row_scan::Kernels* vectors);
void RunningSums(const std::uint8_t* in, std::size_t n, std::uint16_t* out);

// Of a row of 0s and 1s: the 1s in [lo, hi), and the sum of their columns. The lane detector
// asks this of a few spans a row (its windows, the band around a prior fit), so a span is
// summed when asked rather than every row's prefix sums made for it.
struct SpanSums {
  std::int32_t count = 0;
  std::int32_t columns = 0;
};
SpanSums SumSpan(const std::uint8_t* bits, int lo, int hi);

// counts[u] += bits[u] for u in [0, n): a column histogram, a row at a time.
void AddToCounts(const std::uint8_t* bits, std::size_t n, std::int32_t* counts);

}  // namespace cyclops::perception

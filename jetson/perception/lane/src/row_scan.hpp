#pragma once

// Sums along the rows of the bird's-eye view. RunningSums is a serial loop that a compiler
// cannot vectorise: 16 at a time with AVX2 where the CPU has it (a running sum within a vector
// in four shifted adds, then the sum so far carried in), one by one elsewhere.

#include <cstddef>
#include <cstdint>

namespace cyclops::perception {

// out[i] = in[0] + ... + in[i], modulo 2^16: the difference of two is exact wherever the sum
// between them is below 65536.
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

#pragma once

// Running sums along one row of the bird's-eye view, the serial loops of the lane detector
// that a compiler cannot vectorise: 16 at a time with AVX2 where the CPU has it (a running sum
// within a vector in four shifted adds, then the sum so far carried in), one by one elsewhere.

#include <cstddef>
#include <cstdint>

namespace cyclops::perception {

// out[i] = in[0] + ... + in[i], modulo 2^16: the difference of two is exact wherever the sum
// between them is below 65536.
void RunningSums(const std::uint8_t* in, std::size_t n, std::uint16_t* out);

// For a row of 0s and 1s: count[i + 1] = the 1s in [0, i], column[i + 1] = the sum of their
// columns, and count[0] = column[0] = 0.
void RunningCountsAndColumns(const std::uint8_t* bits, std::size_t n, std::int32_t* count,
                             std::int32_t* column);

}  // namespace cyclops::perception

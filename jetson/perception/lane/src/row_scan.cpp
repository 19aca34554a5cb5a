#include "row_scan.hpp"

#include <bit>
#include <cstring>

namespace cyclops::perception {

void RunningSums(const std::uint8_t* in, std::size_t n, std::uint16_t* out,
                 const row_scan::Kernels* vectors) {
  const std::size_t done = vectors == nullptr ? 0 : vectors->running_sums(in, n, out);
  auto sum = done == 0 ? std::uint16_t{0} : out[done - 1];
  for (std::size_t i = done; i < n; ++i) {
    sum = static_cast<std::uint16_t>(sum + in[i]);
    out[i] = sum;
  }
}

void RunningSums(const std::uint8_t* in, std::size_t n, std::uint16_t* out) {
  static const row_scan::Kernels* const widest = row_scan::VectorKernels(VectorWidth::k512);
  RunningSums(in, n, out, widest);
}

SpanSums SumSpan(const std::uint8_t* bits, int lo, int hi) {
  std::int32_t count = 0;
  std::int32_t columns = 0;
  int u = lo;
  // Eight 0/1 bytes at a time in one 64-bit word: a multiply by bytes 1 1 ... 1 sums them into
  // its top byte, one by 7 6 ... 0 (from the top) their offsets; no sum reaches 256, so no byte
  // carries into the next.
  constexpr std::uint64_t kOnes = 0x0101010101010101;
  constexpr std::uint64_t kOffsets = 0x0001020304050607;
  static_assert(std::endian::native == std::endian::little, "byte u + i is the word's byte i");
  for (; u + 8 <= hi; u += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, bits + u, sizeof word);
    const auto n = static_cast<std::int32_t>((word * kOnes) >> 56U);
    count += n;
    columns += n * u + static_cast<std::int32_t>((word * kOffsets) >> 56U);
  }
  for (; u < hi; ++u) {
    count += bits[u];
    columns += bits[u] * u;
  }
  return {count, columns};
}

// Vectorised at -O3 for the build's baseline (SSE2, NEON): a histogram of some rows of one
// frame, too little work to be worth a kernel of its own.
void AddToCounts(const std::uint8_t* bits, std::size_t n, std::int32_t* counts) {
  for (std::size_t u = 0; u < n; ++u) {
    counts[u] += bits[u];
  }
}

}  // namespace cyclops::perception

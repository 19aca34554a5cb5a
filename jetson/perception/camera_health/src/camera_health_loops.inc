// Camera health's sums over a chunk of its grid's samples, a loop the compiler vectorises (at
// -O3). Included into a namespace of each file that builds it for its vectors, with
// CYCLOPS_LOOPS_TARGET defined as the function's target attribute (or as nothing); integer
// sums give the same bits at any width. The including file brings camera_health_kernels.hpp.

CYCLOPS_LOOPS_TARGET ChunkSums SumChunk(const std::uint8_t* samples, const std::uint8_t* previous,
                                        std::size_t n, std::uint32_t level) {
  std::uint32_t sum = 0;
  std::uint32_t sum_sq = 0;
  std::uint32_t saturated = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = samples[i];
    sum += v;
    sum_sq += v * v;
    saturated += v >= level ? 1U : 0U;
  }
  std::uint32_t abs_diff = 0;
  if (previous != nullptr) {
    for (std::size_t i = 0; i < n; ++i) {
      const int d = int{samples[i]} - int{previous[i]};
      abs_diff += static_cast<std::uint32_t>(d < 0 ? -d : d);
    }
  }
  return {sum, sum_sq, saturated, abs_diff};
}

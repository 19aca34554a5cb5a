// ViewBinariser's kernels, whole rows, each a loop the compiler vectorises (at -O3). Included
// into a namespace of each file that builds them for its vectors, with CYCLOPS_LOOPS_TARGET
// defined as the functions' target attribute (or as nothing), so that the loops are written
// once; integer loops give the same bits at any width. It includes nothing: the including file
// brings <cstddef> and <cstdint>.

CYCLOPS_LOOPS_TARGET void AcrossFive(const std::uint8_t* p, std::size_t n, std::uint16_t* out) {
  for (std::size_t u = 0; u < n; ++u) {
    out[u] = static_cast<std::uint16_t>(p[u] + 4 * (p[u + 1] + p[u + 3]) + 6 * p[u + 2] + p[u + 4]);
  }
}

CYCLOPS_LOOPS_TARGET void AcrossThree(const std::uint8_t* p, std::size_t n, std::uint16_t* out) {
  for (std::size_t u = 0; u < n; ++u) {
    out[u] = static_cast<std::uint16_t>(p[u] + 2 * p[u + 1] + p[u + 2]);
  }
}

// 1-4-6-4-1 squared sums to 256: at most 65280 before the rounding, so 16 bits hold it.
CYCLOPS_LOOPS_TARGET void DownFive(const std::uint16_t* a, const std::uint16_t* b,
                                   const std::uint16_t* c, const std::uint16_t* d,
                                   const std::uint16_t* e, std::size_t n, std::uint8_t* out) {
  for (std::size_t u = 0; u < n; ++u) {
    const auto sum = static_cast<std::uint16_t>(a[u] + 4 * (b[u] + d[u]) + 6 * c[u] + e[u] + 128);
    out[u] = static_cast<std::uint8_t>(sum >> 8U);
  }
}

CYCLOPS_LOOPS_TARGET void DownThree(const std::uint16_t* a, const std::uint16_t* b,
                                    const std::uint16_t* c, std::size_t n, std::uint8_t* out) {
  for (std::size_t u = 0; u < n; ++u) {
    const auto sum = static_cast<std::uint16_t>(a[u] + 2 * b[u] + c[u] + 8);
    out[u] = static_cast<std::uint8_t>(sum >> 4U);
  }
}

// out[u] = running[u + box] - running[u]: modulo 2^16, exact since a box's sum is below it.
CYCLOPS_LOOPS_TARGET void Differences(const std::uint16_t* running, std::size_t box, std::size_t n,
                                      std::uint16_t* out) {
  for (std::size_t u = 0; u < n; ++u) {
    out[u] = static_cast<std::uint16_t>(running[u + box] - running[u]);
  }
}

CYCLOPS_LOOPS_TARGET void AddRow(const std::uint16_t* row, std::size_t n, std::uint32_t* sums) {
  for (std::size_t u = 0; u < n; ++u) {
    sums[u] += row[u];
  }
}

// The box's sums move down a row (`enter` comes in, `leave` goes out); then paint where
// blurred - round(box / area) > t, i.e. round(box / area) <= blurred - t - 1, which for an odd
// area is box <= area * (blurred - t - 1) + (area - 1) / 2: no division.
CYCLOPS_LOOPS_TARGET void MoveDownAndCompare(const std::uint16_t* enter, const std::uint16_t* leave,
                                             const std::uint8_t* blurred, const std::uint8_t* valid,
                                             std::int32_t area, std::int32_t t, std::size_t n,
                                             std::uint32_t* sums, std::uint8_t* out) {
  const std::int32_t half = (area - 1) / 2;
  for (std::size_t u = 0; u < n; ++u) {
    const std::uint32_t box = sums[u] + enter[u] - leave[u];
    sums[u] = box;
    const std::int32_t limit = area * (static_cast<std::int32_t>(blurred[u]) - t - 1) + half;
    out[u] = static_cast<std::uint8_t>(
        valid[u] & static_cast<std::uint8_t>(static_cast<std::int32_t>(box) <= limit));
  }
}

CYCLOPS_LOOPS_TARGET void AboveLevel(const std::uint8_t* blurred, const std::uint8_t* valid,
                                     std::int32_t t, std::size_t n, std::uint8_t* out) {
  for (std::size_t u = 0; u < n; ++u) {
    out[u] = static_cast<std::uint8_t>(valid[u] & static_cast<std::uint8_t>(blurred[u] > t));
  }
}

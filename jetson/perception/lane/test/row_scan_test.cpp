#include "../src/row_scan.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace cyclops::perception {
namespace {

// Every length from empty to past the vector path's limit, so that the vector path, its
// one-by-one tail and the one-by-one path for wide rows all meet the naive sums.
TEST(RowScan, RunningSumsMatchTheNaiveOnesAtEveryLength) {
  std::mt19937 rng(3);
  for (std::size_t n = 0; n <= 420; ++n) {
    std::vector<std::uint8_t> in(n);
    for (auto& b : in) {
      b = static_cast<std::uint8_t>(rng());
    }
    std::vector<std::uint16_t> out(n);
    RunningSums(in.data(), n, out.data());
    std::uint16_t sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sum = static_cast<std::uint16_t>(sum + in[i]);  // modulo 2^16, as promised
      ASSERT_EQ(out[i], sum) << "n " << n << ", i " << i;
    }
  }
}

TEST(RowScan, CountsAndColumnsMatchTheNaiveOnesAtEveryLength) {
  std::mt19937 rng(4);
  for (std::size_t n = 0; n <= 420; ++n) {
    std::vector<std::uint8_t> bits(n);
    for (auto& b : bits) {
      b = rng() % 3 == 0 ? 0 : 1;
    }
    std::vector<std::int32_t> count(n + 1, -1);
    std::vector<std::int32_t> column(n + 1, -1);
    RunningCountsAndColumns(bits.data(), n, count.data(), column.data());
    std::int32_t c = 0;
    std::int32_t s = 0;
    ASSERT_EQ(count[0], 0);
    ASSERT_EQ(column[0], 0);
    for (std::size_t u = 0; u < n; ++u) {
      c += bits[u];
      s += bits[u] * static_cast<std::int32_t>(u);
      ASSERT_EQ(count[u + 1], c) << "n " << n << ", u " << u;
      ASSERT_EQ(column[u + 1], s) << "n " << n << ", u " << u;
    }
  }
}

}  // namespace
}  // namespace cyclops::perception

#include "../src/row_scan.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "cyclops/common/testing/vector_paths.hpp"

namespace cyclops::perception {
namespace {

class RunningSumsPath : public VectorPathTest {};

// Every length from empty to past the vector path's limit, so that the vector path, its
// one-by-one tail and the one-by-one path for wide rows all meet the naive sums.
TEST_P(RunningSumsPath, MatchTheNaiveOnesAtEveryLength) {
  const row_scan::Kernels* vectors = row_scan::VectorKernels(GetParam());
  ASSERT_EQ(vectors == nullptr, GetParam() == VectorWidth::kNone);
  std::mt19937 rng(3);
  for (std::size_t n = 0; n <= 420; ++n) {
    std::vector<std::uint8_t> in(n);
    for (auto& b : in) {
      b = static_cast<std::uint8_t>(rng());
    }
    std::vector<std::uint16_t> out(n);
    RunningSums(in.data(), n, out.data(), vectors);
    std::uint16_t sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sum = static_cast<std::uint16_t>(sum + in[i]);  // modulo 2^16, as promised
      ASSERT_EQ(out[i], sum) << "n " << n << ", i " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, RunningSumsPath, AllVectorPaths(), VectorPathName);

// Every span of rows up to past a vector's width, so that a vectorised loop's body and tail
// both meet the naive sums.
TEST(RowScan, SpanSumsMatchTheNaiveOnesForEverySpan) {
  std::mt19937 rng(4);
  for (int n = 0; n <= 70; ++n) {
    std::vector<std::uint8_t> bits(static_cast<std::size_t>(n));
    for (auto& b : bits) {
      b = rng() % 3 == 0 ? 0 : 1;
    }
    for (int lo = 0; lo <= n; ++lo) {
      for (int hi = lo; hi <= n; ++hi) {
        std::int32_t count = 0;
        std::int32_t columns = 0;
        for (int u = lo; u < hi; ++u) {
          count += bits[static_cast<std::size_t>(u)];
          columns += bits[static_cast<std::size_t>(u)] * u;
        }
        const SpanSums sums = SumSpan(bits.data(), lo, hi);
        ASSERT_EQ(sums.count, count) << "n " << n << ", [" << lo << ", " << hi << ")";
        ASSERT_EQ(sums.columns, columns) << "n " << n << ", [" << lo << ", " << hi << ")";
      }
    }
  }
}

TEST(RowScan, CountsAddUpRowByRow) {
  std::mt19937 rng(5);
  for (const std::size_t n : {0U, 1U, 31U, 64U, 193U, 420U}) {
    std::vector<std::int32_t> counts(n, 7);
    std::vector<std::int32_t> expected(n, 7);
    for (int row = 0; row < 5; ++row) {
      std::vector<std::uint8_t> bits(n);
      for (std::size_t u = 0; u < n; ++u) {
        bits[u] = rng() % 2 == 0 ? 0 : 1;
        expected[u] += bits[u];
      }
      AddToCounts(bits.data(), n, counts.data());
    }
    EXPECT_EQ(counts, expected) << "n " << n;
  }
}

}  // namespace
}  // namespace cyclops::perception

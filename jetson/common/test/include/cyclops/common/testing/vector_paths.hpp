#pragma once

// Tests of one vector path each. A path asked for wider vectors than the CPU has runs the
// narrower one (AtMostCpus), so a "bit for bit" test of 512-bit vectors on a CPU without them
// would pass having run 256-bit ones: such a test is skipped instead, and says why. Every width is
// listed on every build, so that a report shows the paths this CPU did not run.

#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <string_view>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops {

class VectorPathTest : public ::testing::TestWithParam<VectorWidth> {
 protected:
  void SetUp() override {
    if (!FamilyHasVectors(GetParam())) {
      GTEST_SKIP() << "this build's CPU family has no kernels of " << ToString(GetParam())
                   << ": that path is not run here";
    }
    if (!CpuRuns(GetParam())) {
      GTEST_SKIP() << "this CPU lacks " << ToString(GetParam()) << ": that path is not run here";
    }
  }
};

// Every width, widest first, the portable path (kNone) last.
inline auto AllVectorPaths() {
  return ::testing::Values(VectorWidth::k512, VectorWidth::k256, VectorWidth::k128,
                           VectorWidth::kNone);
}

// The same without the portable path: for tests that compare the vector paths with it.
inline auto VectorPathsOnly() {
  return ::testing::Values(VectorWidth::k512, VectorWidth::k256, VectorWidth::k128);
}

// The path's name (ToString) without its punctuation: the instance's name.
inline std::string VectorPathName(const ::testing::TestParamInfo<VectorWidth>& info) {
  std::string name;
  for (const char c : std::string_view(ToString(info.param))) {
    if (std::isalnum(static_cast<unsigned char>(c)) != 0) {
      name += c;
    }
  }
  return name;
}

}  // namespace cyclops

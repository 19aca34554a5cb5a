#pragma once

// Tests of one vector path each. A path asked for wider vectors than the CPU has runs the
// narrower one (AtMostCpus), so a "bit for bit" test of AVX-512 on a CPU without it would pass
// having run AVX2: such a test is skipped instead, and says why.

#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <string_view>

#include "cyclops/common/cpu_features.hpp"

namespace cyclops {

class VectorPathTest : public ::testing::TestWithParam<VectorWidth> {
 protected:
  void SetUp() override {
    if (!CpuRuns(GetParam())) {
      GTEST_SKIP() << "this CPU lacks " << ToString(GetParam()) << ": that path is not run here";
    }
  }
};

// The path's name without its punctuation ("AVX512"): the instance's name.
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

#include "cyclops/control/lateral/gain_schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cyclops::control {
namespace {

TEST(GainSchedule, InterpolatesBetweenPointsAndHoldsBeyondTheEnds) {
  const auto s = GainSchedule::Create({{0.5, 2.0}, {1.0, 1.0}, {1.5, 0.5}});
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->At(0.0), 2.0);
  EXPECT_DOUBLE_EQ(s->At(0.75), 1.5);
  EXPECT_DOUBLE_EQ(s->At(1.25), 0.75);
  EXPECT_DOUBLE_EQ(s->At(3.0), 0.5);
  EXPECT_DOUBLE_EQ(GainSchedule::Constant(1.7).At(9.0), 1.7);
}

TEST(GainSchedule, RefusesEmptyUnorderedOrNonFiniteTables) {
  EXPECT_FALSE(GainSchedule::Create({}).ok());
  EXPECT_FALSE(GainSchedule::Create({{1.0, 1.0}, {1.0, 2.0}}).ok());
  EXPECT_FALSE(GainSchedule::Create({{1.0, 1.0}, {0.5, 2.0}}).ok());
  EXPECT_FALSE(GainSchedule::Create({{0.0, std::nan("")}}).ok());
}

}  // namespace
}  // namespace cyclops::control

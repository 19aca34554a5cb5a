#include "cyclops/control/supervisor/link_latency.hpp"

#include <gtest/gtest.h>

namespace cyclops::control {
namespace {

TEST(LinkLatency, APlatoonNetworksFewMillisecondsAreNotLate) {
  LinkLatency link;
  for (int i = 0; i < 100; ++i) {
    link.OnSample(0.005 + 0.005 * (i % 2));
  }
  EXPECT_FALSE(link.late());
  EXPECT_FALSE(link.stale());
  EXPECT_NEAR(link.age_s(), 0.0075, 0.003);
}

TEST(LinkLatency, FiftyMillisecondsGiveOrTakeTwentyIsLateNotStale) {
  LinkLatency link;
  for (int i = 0; i < 30; ++i) {
    link.OnSample(0.03 + 0.04 * ((i * 7) % 5) / 4.0);  // 30..70 ms
  }
  EXPECT_TRUE(link.late());
  EXPECT_FALSE(link.stale());
  EXPECT_NEAR(link.age_s(), 0.05, 0.015);
}

TEST(LinkLatency, ThreeHundredMillisecondsIsStaleAndItClearsWithHysteresis) {
  LinkLatency link;
  for (int i = 0; i < 30; ++i) {
    link.OnSample(0.3);
  }
  EXPECT_TRUE(link.late());
  EXPECT_TRUE(link.stale());
  // Back to a few milliseconds: stale goes first, late once the average is well under.
  int stale_until = -1;
  int late_until = -1;
  for (int i = 0; i < 60; ++i) {
    link.OnSample(0.005);
    stale_until = link.stale() ? i : stale_until;
    late_until = link.late() ? i : late_until;
  }
  EXPECT_FALSE(link.late());
  EXPECT_FALSE(link.stale());
  EXPECT_LT(stale_until, late_until);
  EXPECT_GT(late_until, 5);  // not at the first good sample
}

TEST(LinkLatency, AnAgeFromAFastClockCountsAsNone) {
  LinkLatency link;
  link.OnSample(-0.5);
  EXPECT_EQ(link.age_s(), 0.0);
}

}  // namespace
}  // namespace cyclops::control

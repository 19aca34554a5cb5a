#include "cyclops/control/longitudinal/speed_profile.hpp"

#include <gtest/gtest.h>

namespace cyclops::control {
namespace {

TEST(SpeedProfile, RampsTowardTheTargetAtItsLimits) {
  SpeedProfile profile;  // 0.3 m/s^2 up, 0.5 down
  for (int k = 0; k < 10; ++k) {
    profile.Step(1.2, 0.1);
  }
  EXPECT_NEAR(profile.reference_mps(), 0.3, 1e-12);
  for (int k = 0; k < 40; ++k) {
    profile.Step(1.2, 0.1);
  }
  EXPECT_DOUBLE_EQ(profile.reference_mps(), 1.2);
  profile.Step(0.0, 0.1);
  EXPECT_NEAR(profile.reference_mps(), 1.15, 1e-12);
}

TEST(SpeedProfile, NeverExceedsTheLaneLimitOrGoesNegative) {
  SpeedProfile profile;
  for (int k = 0; k < 200; ++k) {
    profile.Step(5.0, 0.1);
  }
  EXPECT_DOUBLE_EQ(profile.reference_mps(), 1.4);
  for (int k = 0; k < 200; ++k) {
    profile.Step(-1.0, 0.1);
  }
  EXPECT_DOUBLE_EQ(profile.reference_mps(), 0.0);
}

TEST(SpeedProfile, HoldLowersTheReferenceAtOnce) {
  SpeedProfile profile;
  for (int k = 0; k < 100; ++k) {
    profile.Step(1.0, 0.1);
  }
  profile.Hold(0.0);
  EXPECT_EQ(profile.reference_mps(), 0.0);
}

}  // namespace
}  // namespace cyclops::control

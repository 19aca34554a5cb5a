#include "cyclops/comms/param_names.hpp"

#include <gtest/gtest.h>

namespace cyclops::comms {
namespace {

TEST(ParamNames, AreTheIdsInLowerCaseWithoutThePrefix) {
  EXPECT_EQ(ParamName(cyclops_link_ParamId_PARAM_SPEED_KP), "speed_kp");
  EXPECT_EQ(ParamName(cyclops_link_ParamId_PARAM_SERVO_CENTER_US), "servo_center_us");
}

TEST(ParamNames, RoundTripForEveryId) {
  for (const cyclops_link_ParamId id : AllParamIds()) {
    ASSERT_EQ(ParamIdFromName(ParamName(id)), id) << ParamName(id);
  }
  EXPECT_FALSE(ParamIdFromName("speed_kq").has_value());
  EXPECT_FALSE(ParamIdFromName("unspecified").has_value());
}

}  // namespace
}  // namespace cyclops::comms

#include "cyclops/fw/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace cyclops::fw {
namespace {

TEST(Params, DefaultsArePaperValuesAndConsistent) {
  const Params p;
  EXPECT_FLOAT_EQ(p.speed_kf, 1.0f);
  EXPECT_FLOAT_EQ(p.speed_kp, 0.8f);
  EXPECT_FLOAT_EQ(p.speed_ki_per_s, 2.0f);
  EXPECT_FLOAT_EQ(p.speed_ka, 0.0001f);
  EXPECT_FLOAT_EQ(p.speed_max_mps, 2.0f);
  for (std::uint32_t truck = 0; truck < 4; ++truck) {
    EXPECT_TRUE(ParamsConsistent(Params::ForTruck(truck))) << truck;
  }
  EXPECT_FLOAT_EQ(Params::ForTruck(1).motor_a_mps_per_us2, -2.0975e-5f);
  EXPECT_FLOAT_EQ(Params::ForTruck(2).motor_c_mps, -42.3682f);
}

TEST(Params, EveryDefaultLiesInItsRange) {
  const Params p;
  for (const ParamSpec& spec : ParamSpecs()) {
    const float v = p.*(spec.field);
    EXPECT_GE(v, spec.min) << cyclops_link_ParamId_name(spec.id);
    EXPECT_LE(v, spec.max) << cyclops_link_ParamId_name(spec.id);
  }
}

TEST(Params, SetAppliesAValidValue) {
  Params p;
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SPEED_KP, 1.2f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_OK);
  EXPECT_FLOAT_EQ(p.speed_kp, 1.2f);
}

TEST(Params, RejectsUnknownNonFiniteAndOutOfRangeValuesLeavingTheSetUnchanged) {
  Params p;
  const Params before = p;
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_UNSPECIFIED, 1.0f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_UNKNOWN_ID);
  EXPECT_EQ(SetParam(p, static_cast<cyclops_link_ParamId>(30), 1.0f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_UNKNOWN_ID);
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SPEED_KP, std::nanf(""), false),
            cyclops_link_ParamStatus_PARAM_STATUS_NOT_FINITE);
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SPEED_KP, std::numeric_limits<float>::infinity(),
                     false),
            cyclops_link_ParamStatus_PARAM_STATUS_NOT_FINITE);
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SPEED_KP, -0.1f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SPEED_MAX_MPS, 30.0f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_OUT_OF_RANGE);
  EXPECT_EQ(std::memcmp(&p, &before, sizeof p), 0);
}

TEST(Params, CalibrationChangesOnlyWhileOutputsAreNeutral) {
  Params p;
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SERVO_CENTER_US, 1500.0f, true),
            cyclops_link_ParamStatus_PARAM_STATUS_BUSY);
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_COMMAND_TIMEOUT_MS, 50.0f, true),
            cyclops_link_ParamStatus_PARAM_STATUS_BUSY);
  // Gains may be tuned live.
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SPEED_KI_PER_S, 1.0f, true),
            cyclops_link_ParamStatus_PARAM_STATUS_OK);
}

TEST(Params, RejectsAnInconsistentSet) {
  Params p;
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_SERVO_MIN_US, 1490.0f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_INCONSISTENT);
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_COMMAND_TIMEOUT_MS, 600.0f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_INCONSISTENT);
  // A map whose vertex falls below neutral cannot be inverted over the forward range.
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_MOTOR_A_MPS_PER_US2, -1e-4f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_INCONSISTENT);
  EXPECT_FLOAT_EQ(p.servo_min_us, 1200.0f);
}

TEST(Params, IntegerParametersRound) {
  Params p;
  EXPECT_EQ(SetParam(p, cyclops_link_ParamId_PARAM_LOOP_PERIOD_MS, 4.6f, false),
            cyclops_link_ParamStatus_PARAM_STATUS_OK);
  EXPECT_FLOAT_EQ(p.loop_period_ms, 5.0f);
}

TEST(Params, GetReadsTheTable) {
  const Params p = Params::ForTruck(2);
  EXPECT_EQ(GetParam(p, cyclops_link_ParamId_PARAM_TRUCK_ID), 2.0f);
  EXPECT_FALSE(GetParam(p, cyclops_link_ParamId_PARAM_UNSPECIFIED).has_value());
}

}  // namespace
}  // namespace cyclops::fw

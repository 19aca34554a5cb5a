#include "cyclops/comms/platoon/wire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cyclops::comms::platoon {
namespace {

PlatoonState SomeState() {
  PlatoonState s;
  s.truck_id = 2;
  s.sequence = 41;
  s.mode = Mode::kDegraded;
  s.faults = kFaultCameraUnhealthy | kFaultLaneLost;
  s.cause = kFaultCameraUnhealthy;
  s.speed_mps = 0.81;
  s.reference_mps = 0.8;
  s.gap_m = 0.79;
  s.lane_offset_m = -0.012;
  s.target_speed_mps = 0.8;
  s.target_gap_m = 0.8;
  s.path_curvature_per_m = 0.19;
  s.stop_platoon = true;
  return s;
}

TEST(PlatoonWire, StateRoundTripsEveryField) {
  const PlatoonState s = SomeState();
  const WireState w = ToWire(s, 1'700'000'000'123'456'789);
  EXPECT_EQ(w.stamp_ns, 1'700'000'000'123'456'789);
  const TimePoint local(std::chrono::seconds(5));
  const auto back = FromWire(w, local);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->truck_id, 2u);
  EXPECT_EQ(back->sequence, 41u);
  EXPECT_EQ(back->stamp, local);
  EXPECT_EQ(back->mode, Mode::kDegraded);
  EXPECT_EQ(back->faults, s.faults);
  EXPECT_EQ(back->cause, s.cause);
  EXPECT_EQ(back->speed_mps, s.speed_mps);
  EXPECT_EQ(back->reference_mps, s.reference_mps);
  EXPECT_EQ(back->gap_m, s.gap_m);
  EXPECT_EQ(back->lane_offset_m, s.lane_offset_m);
  EXPECT_EQ(back->lane_keeping_error_m, std::nullopt);  // unknown crosses as unknown
  EXPECT_EQ(back->target_speed_mps, s.target_speed_mps);
  EXPECT_EQ(back->target_gap_m, s.target_gap_m);
  EXPECT_EQ(back->path_curvature_per_m, s.path_curvature_per_m);
  EXPECT_TRUE(back->stop_platoon);
}

TEST(PlatoonWire, StateWithAnUnknownModeOrANonFiniteNumberIsRefused) {
  WireState w = ToWire(SomeState(), 0);
  w.mode = 4;
  const auto bad_mode = FromWire(w, {});
  ASSERT_FALSE(bad_mode.ok());
  EXPECT_NE(bad_mode.status().message().find("mode 4 is unknown"), std::string::npos);

  w = ToWire(SomeState(), 0);
  w.gap_m = std::numeric_limits<double>::quiet_NaN();
  const auto nan_gap = FromWire(w, {});
  ASSERT_FALSE(nan_gap.ok());
  EXPECT_NE(nan_gap.status().message().find("gap_m is not finite"), std::string::npos);
}

TEST(PlatoonWire, CommandTakesTheReceiversSequenceAndIsChecked) {
  CenterCommand c;
  c.sequence = 900;
  c.target_speed_mps = 1.0;
  c.target_gap_m = 0.6;
  c.emergency_stop = true;
  const WireCommand w = ToWire(c, "a-centre-with-a-name-longer-than-the-wire-allows", 7);
  EXPECT_EQ(WireString(w.issuer, sizeof w.issuer), "a-centre-with-a-name-longer-tha");
  const auto back = FromWire(w, 3, {});
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->sequence, 3u);
  EXPECT_EQ(back->target_speed_mps, 1.0);
  EXPECT_EQ(back->target_gap_m, 0.6);
  EXPECT_TRUE(back->emergency_stop);
  EXPECT_FALSE(back->clear_emergency_stop);

  WireCommand negative = w;
  negative.target_speed_mps = -0.5;
  EXPECT_FALSE(FromWire(negative, 4, {}).ok());
  WireCommand no_gap = w;
  no_gap.target_gap_m = 0.0;
  EXPECT_FALSE(FromWire(no_gap, 4, {}).ok());
  WireCommand inf = w;
  inf.target_speed_mps = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(FromWire(inf, 4, {}).ok());
}

TEST(PlatoonWire, ModeChangeEventSaysWhoWhatAndWhy) {
  const WireEvent e = ModeChangeEvent(1, 5, 99, Mode::kNormal, SomeState());
  EXPECT_EQ(e.truck_id, 1u);
  EXPECT_EQ(e.sequence_number, 5u);
  EXPECT_EQ(e.mode, static_cast<std::uint8_t>(Mode::kDegraded));
  EXPECT_EQ(e.previous_mode, static_cast<std::uint8_t>(Mode::kNormal));
  EXPECT_EQ(WireString(e.text, sizeof e.text),
            "FV1 NORMAL -> DEGRADED (" + FaultNames(kFaultCameraUnhealthy) + ")");
}

TEST(PlatoonWire, TheFirstStateSaysWhereTheTruckStarts) {
  PlatoonState s;
  s.mode = Mode::kSafeStop;
  s.cause = kFaultFirmwareLink;
  const WireEvent e = ModeChangeEvent(0, 1, 0, Mode::kSafeStop, s);
  EXPECT_EQ(WireString(e.text, sizeof e.text),
            "LV in SAFE_STOP (" + FaultNames(kFaultFirmwareLink) + ")");
}

TEST(PlatoonWire, TruckNames) {
  EXPECT_EQ(TruckName(0), "LV");
  EXPECT_EQ(TruckName(2), "FV2");
}

}  // namespace
}  // namespace cyclops::comms::platoon

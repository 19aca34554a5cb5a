#include "center_service.hpp"

#include <gtest/gtest.h>

#include "../../../comms/platoon/test/dds_test_support.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"

namespace cyclops::apps {
namespace {

using comms::platoon::testing::MakeNode;
using comms::platoon::testing::WaitFor;
using std::chrono::milliseconds;

class FixedClock final : public Clock {
 public:
  TimePoint Now() const override { return now; }
  TimePoint now{std::chrono::seconds(100)};
};

TEST(CenterService, RepublishesItsTargetsAndTheEstopUntilCleared) {
  auto centre_node = MakeNode();
  auto lv_node = MakeNode();
  ASSERT_TRUE(centre_node && lv_node);
  CenterConfig config;
  config.rate_hz = 10.0;
  CenterService centre(config, *centre_node);
  FixedClock clock;
  comms::platoon::DdsPlatoonTransport lv(*lv_node, clock, 0);
  ASSERT_TRUE(WaitFor([&] { return centre_node->matched().command_readers >= 1; }));
  ASSERT_TRUE(centre.SetTargets(0.8, 1.0).ok());

  // Ticks 10 ms apart over 0.5 s: a command every 100 ms, so 5 reach the leader.
  std::vector<CenterCommand> heard;
  const auto hear = [&] {  // always true, so that it can lead a condition
    for (auto& m : lv.Receive()) {
      heard.push_back(std::get<CenterCommand>(m));
    }
    return true;
  };
  TimePoint t = clock.now;
  const auto run = [&](int ticks) {
    for (int i = 0; i < ticks; ++i) {
      centre.Tick(t, comms::platoon::WallClockNs());
      t += milliseconds(10);
      std::this_thread::sleep_for(milliseconds(1));
      hear();
    }
  };
  run(50);
  ASSERT_TRUE(WaitFor([&] { return hear() && heard.size() >= 5; }));
  EXPECT_EQ(heard.size(), 5u);
  EXPECT_EQ(heard.back().target_speed_mps, 0.8);
  EXPECT_EQ(heard.back().target_gap_m, 1.0);
  EXPECT_FALSE(heard.back().emergency_stop);

  centre.EmergencyStop();
  heard.clear();
  run(1);
  ASSERT_TRUE(WaitFor([&] { return hear() && !heard.empty(); }));
  EXPECT_TRUE(heard.back().emergency_stop);  // at once, not at the next period
  EXPECT_TRUE(centre.Snapshot(t)["emergency_stop"].get<bool>());

  centre.Clear();
  heard.clear();
  run(1);
  ASSERT_TRUE(WaitFor([&] { return hear() && !heard.empty(); }));
  EXPECT_FALSE(heard.back().emergency_stop);
  EXPECT_TRUE(heard.back().clear_emergency_stop);
  // The clear is repeated for a second, then dropped.
  heard.clear();
  run(120);
  WaitFor([&] { return !hear(); }, milliseconds(100));
  ASSERT_FALSE(heard.empty());
  EXPECT_FALSE(heard.back().clear_emergency_stop);
}

TEST(CenterService, RefusesTargetsOutsideTheLimits) {
  auto node = MakeNode();
  ASSERT_TRUE(node);
  CenterService centre(CenterConfig{}, *node);
  EXPECT_NE(centre.SetTargets(2.0, 1.0).message().find("speed_mps"), std::string::npos);
  EXPECT_NE(centre.SetTargets(1.0, 0.1).message().find("gap_m"), std::string::npos);
  EXPECT_FALSE(centre.SetTargets(std::nan(""), 1.0).ok());
  const auto status = centre.Snapshot(TimePoint{});
  EXPECT_EQ(status["targets"]["speed_mps"].get<double>(), 0.0);
  EXPECT_EQ(status["targets"]["gap_m"].get<double>(), 1.2);
}

TEST(CenterService, ShowsEveryTruckAndItsEvents) {
  auto centre_node = MakeNode();
  auto fv1_node = MakeNode();
  ASSERT_TRUE(centre_node && fv1_node);
  CenterService centre(CenterConfig{}, *centre_node);
  FixedClock clock;
  comms::platoon::DdsPlatoonTransport fv1(*fv1_node, clock, 1);
  ASSERT_TRUE(WaitFor([&] { return fv1_node->matched().state_readers >= 1; }));
  PlatoonState s;
  s.mode = Mode::kDegraded;
  s.cause = kFaultCameraUnhealthy;
  s.speed_mps = 0.7;
  s.gap_m = 0.9;
  fv1.Publish(s);
  TimePoint t = clock.now;
  ASSERT_TRUE(WaitFor([&] {
    centre.Tick(t, comms::platoon::WallClockNs());
    const auto st = centre.Snapshot(t);
    return st["trucks"].size() == 1 && st["events"].size() == 1;
  }));
  const auto st = centre.Snapshot(t + milliseconds(100));
  const auto& truck = st["trucks"][0];
  EXPECT_EQ(truck["name"], "FV1");
  EXPECT_EQ(truck["mode"], "DEGRADED");
  EXPECT_EQ(truck["speed_mps"].get<double>(), 0.7);
  EXPECT_FALSE(truck["stale"].get<bool>());
  EXPECT_EQ(st["events"][0]["text"].get<std::string>().rfind("FV1 in DEGRADED", 0), 0u);
  EXPECT_TRUE(centre.Snapshot(t + milliseconds(600))["trucks"][0]["stale"].get<bool>());
}

}  // namespace
}  // namespace cyclops::apps

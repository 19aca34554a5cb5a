#include "cyclops/comms/platoon/dds_transport.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cyclops/common/clock.hpp"
#include "dds_test_support.hpp"

namespace cyclops::comms::platoon {
namespace {

using testing::MakeNode;
using testing::WaitFor;

class FixedClock final : public Clock {
 public:
  TimePoint Now() const override { return now; }
  TimePoint now{std::chrono::seconds(100)};
};

// Everything a transport hands over within the wait.
std::vector<PlatoonMessage> ReceiveSome(DdsPlatoonTransport& t, std::size_t count) {
  std::vector<PlatoonMessage> got;
  WaitFor([&] {
    for (auto& m : t.Receive()) {
      got.push_back(m);
    }
    return got.size() >= count;
  });
  return got;
}

TEST(DdsPlatoonTransport, TrucksHearEachOtherRenumberedAndStampedOnTheirOwnClock) {
  auto node_lv = MakeNode();
  auto node_fv1 = MakeNode();
  ASSERT_TRUE(node_lv && node_fv1);
  FixedClock clock;
  std::int64_t wall_ns = 5'000'000'000;
  const auto wall = [&] { return wall_ns; };
  DdsPlatoonTransport lv(*node_lv, clock, 0, nullptr, wall);
  DdsPlatoonTransport fv1(*node_fv1, clock, 1, nullptr, wall);
  ASSERT_TRUE(WaitFor([&] { return node_lv->matched().state_readers >= 1; }));

  PlatoonState s;
  s.sequence = 500;  // the leader's own numbering
  s.speed_mps = 0.6;
  s.target_gap_m = 1.2;
  lv.Publish(s);
  auto got = ReceiveSome(fv1, 1);
  ASSERT_EQ(got.size(), 1u);
  auto* state = std::get_if<PlatoonState>(&got[0]);
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->truck_id, 0u);
  EXPECT_EQ(state->sequence, 1u);
  EXPECT_EQ(state->stamp, clock.now);  // no latency on the test's wall clock
  EXPECT_EQ(state->target_gap_m, 1.2);

  // 20 ms later on the wall clock, the follower's stamp is 20 ms before its now.
  s.sequence = 501;
  lv.Publish(s);
  wall_ns += 20'000'000;
  got = ReceiveSome(fv1, 1);
  ASSERT_EQ(got.size(), 1u);
  state = std::get_if<PlatoonState>(&got[0]);
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->sequence, 2u);
  EXPECT_EQ(state->stamp, clock.now - std::chrono::milliseconds(20));
  EXPECT_EQ(fv1.counters().states_accepted, 2u);
  EXPECT_EQ(lv.counters().states_published, 2u);

  // Two states lost on the way: the renumbering keeps the gap, for the follower's loss monitor.
  s.sequence = 504;
  lv.Publish(s);
  got = ReceiveSome(fv1, 1);
  ASSERT_EQ(got.size(), 1u);
  state = std::get_if<PlatoonState>(&got[0]);
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->sequence, 5u);

  // Two states between two takes (the cycles in phase): both are handed over, none is lost in
  // the reader's own cache.
  s.sequence = 505;
  lv.Publish(s);
  s.sequence = 506;
  lv.Publish(s);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // loopback: both arrived
  got = fv1.Receive();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(std::get<PlatoonState>(got[0]).sequence, 6u);
  EXPECT_EQ(std::get<PlatoonState>(got[1]).sequence, 7u);
}

TEST(DdsPlatoonTransport, ModeChangesArePublishedAsEvents) {
  auto node = MakeNode();
  auto observer = MakeNode();
  ASSERT_TRUE(node && observer);
  FixedClock clock;
  DdsPlatoonTransport fv2(*node, clock, 2);
  PlatoonState s;
  s.mode = Mode::kNormal;
  fv2.Publish(s);
  fv2.Publish(s);
  s.mode = Mode::kEmergencyStop;
  s.cause = kFaultLidarLost;
  fv2.Publish(s);
  EXPECT_EQ(fv2.counters().events_published, 2u);
  std::vector<Received<WireEvent>> events;
  ASSERT_TRUE(WaitFor([&] {
    for (auto& e : observer->TakeEvents()) {
      events.push_back(e);
    }
    return events.size() >= 2;
  }));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(WireString(events[0].data.text, sizeof events[0].data.text), "FV2 in NORMAL");
  EXPECT_EQ(WireString(events[1].data.text, sizeof events[1].data.text),
            "FV2 NORMAL -> EMERGENCY_STOP (" + FaultNames(kFaultLidarLost) + ")");
}

TEST(DdsPlatoonTransport, OnlyNewerCommandsReachTheStackAndBadOnesAreCounted) {
  auto centre = MakeNode();
  auto node = MakeNode();
  ASSERT_TRUE(centre && node);
  FixedClock clock;
  DdsPlatoonTransport lv(*node, clock, 0);
  ASSERT_TRUE(WaitFor([&] { return centre->matched().command_readers >= 1; }));
  CenterCommand c;
  c.target_speed_mps = 0.8;
  c.target_gap_m = 1.0;
  const std::int64_t t = WallClockNs();
  ASSERT_TRUE(centre->Write(ToWire(c, "centre", t)).ok());
  auto got = ReceiveSome(lv, 1);
  ASSERT_EQ(got.size(), 1u);
  const auto* command = std::get_if<CenterCommand>(&got[0]);
  ASSERT_NE(command, nullptr);
  EXPECT_EQ(command->sequence, 1u);
  EXPECT_EQ(command->target_speed_mps, 0.8);

  // From a second issuer with an older stamp: not newer, so not taken (the reader's
  // by-source-timestamp order drops it, or the transport does).
  auto other = MakeNode();
  ASSERT_TRUE(other);
  ASSERT_TRUE(WaitFor([&] { return other->matched().command_readers >= 1; }));
  ASSERT_TRUE(other->Write(ToWire(c, "old-centre", t - 1'000'000)).ok());
  c.target_speed_mps = -1.0;
  ASSERT_TRUE(centre->Write(ToWire(c, "centre", t + 1'000'000)).ok());
  std::vector<PlatoonMessage> later;
  ASSERT_TRUE(WaitFor([&] {
    for (auto& m : lv.Receive()) {
      later.push_back(m);
    }
    return lv.counters().rejected >= 1;
  }));
  EXPECT_TRUE(later.empty());
  EXPECT_EQ(lv.counters().commands_accepted, 1u);
  EXPECT_NE(lv.last_rejection().find("target speed below 0"), std::string::npos);
}

}  // namespace
}  // namespace cyclops::comms::platoon

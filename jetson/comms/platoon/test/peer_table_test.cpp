#include "cyclops/comms/platoon/peer_table.hpp"

#include <gtest/gtest.h>

namespace cyclops::comms::platoon {
namespace {

using std::chrono::milliseconds;

WireState State(std::uint32_t id, std::uint32_t sequence) {
  WireState w{};
  w.truck_id = id;
  w.sequence_number = sequence;
  return w;
}

TEST(PeerTable, NewerStatesReplaceAndGapsAreCountedAsLost) {
  PeerTable table;
  const TimePoint t0(std::chrono::seconds(10));
  EXPECT_TRUE(table.Update(State(1, 10), 1000, 1500, t0));
  EXPECT_TRUE(table.Update(State(1, 11), 2000, 2300, t0 + milliseconds(33)));
  EXPECT_TRUE(table.Update(State(1, 14), 3000, 3100, t0 + milliseconds(66)));
  const PeerRecord* r = table.Find(1);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->state.sequence_number, 14u);
  EXPECT_EQ(r->samples, 3u);
  EXPECT_EQ(r->missing, 2u);
  EXPECT_EQ(r->latency_ns, 100);
  EXPECT_EQ(table.Find(2), nullptr);
}

TEST(PeerTable, OlderOrRepeatedStatesAreDroppedAcrossTheWrap) {
  PeerTable table;
  const TimePoint t0(std::chrono::seconds(10));
  EXPECT_TRUE(table.Update(State(3, 0xFFFF'FFFEu), 0, 0, t0));
  EXPECT_TRUE(table.Update(State(3, 1), 0, 0, t0 + milliseconds(10)));  // wrapped: ahead by 3
  EXPECT_FALSE(table.Update(State(3, 0xFFFF'FFFFu), 0, 0, t0 + milliseconds(20)));
  EXPECT_FALSE(table.Update(State(3, 1), 0, 0, t0 + milliseconds(30)));
  const PeerRecord* r = table.Find(3);
  EXPECT_EQ(r->state.sequence_number, 1u);
  EXPECT_EQ(r->missing, 2u);
  EXPECT_EQ(r->out_of_order, 2u);
}

TEST(PeerTable, ARestartedTruckIsHeardAgainAfterASilence) {
  PeerTable table;
  const TimePoint t0(std::chrono::seconds(10));
  EXPECT_TRUE(table.Update(State(1, 5000), 0, 0, t0));
  EXPECT_FALSE(table.Update(State(1, 1), 0, 0, t0 + milliseconds(500)));
  EXPECT_TRUE(table.Update(State(1, 2), 0, 0, t0 + milliseconds(1600)));
  EXPECT_EQ(table.Find(1)->restarts, 1u);
  EXPECT_EQ(table.Find(1)->state.sequence_number, 2u);
}

TEST(PeerTable, ViewMarksStalePeers) {
  PeerTable table;
  const TimePoint t0(std::chrono::seconds(10));
  table.Update(State(0, 1), 0, 0, t0);
  table.Update(State(1, 1), 0, 0, t0 + milliseconds(400));
  const auto view = table.View(t0 + milliseconds(500), milliseconds(300));
  ASSERT_EQ(view.size(), 2u);
  EXPECT_EQ(view[0].truck_id, 0u);
  EXPECT_TRUE(view[0].stale);
  EXPECT_NEAR(view[0].age_s, 0.5, 1e-9);
  EXPECT_FALSE(view[1].stale);
}

}  // namespace
}  // namespace cyclops::comms::platoon

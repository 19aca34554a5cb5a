#include "cyclops/comms/platoon/dds_node.hpp"

#include <gtest/gtest.h>

#include "dds_test_support.hpp"

namespace cyclops::comms::platoon {
namespace {

using testing::MakeNode;
using testing::WaitFor;

TEST(PlatoonNode, StateReachesTheOtherNodeNeverItsWriter) {
  auto a = MakeNode();
  auto b = MakeNode();
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(WaitFor([&] { return a->matched().state_readers >= 1; }));
  WireState s{};
  s.truck_id = 1;
  s.sequence_number = 7;
  s.stamp_ns = 123'456'789;
  s.speed_mps = 0.9;
  ASSERT_TRUE(a->Write(s).ok());
  std::vector<Received<WireState>> got;
  ASSERT_TRUE(WaitFor([&] {
    for (auto& r : b->TakeStates()) {
      got.push_back(r);
    }
    return !got.empty();
  }));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data.truck_id, 1u);
  EXPECT_EQ(got[0].data.speed_mps, 0.9);
  EXPECT_EQ(got[0].source_ns, 123'456'789);  // the stamp is the DDS source timestamp
  EXPECT_TRUE(a->TakeStates().empty());
  EXPECT_EQ(a->counters().states_written, 1u);
  EXPECT_EQ(b->counters().states_taken, 1u);
}

TEST(PlatoonNode, ALateJoinerGetsTheLastCommandAndTheEvents) {
  auto centre = MakeNode();
  ASSERT_TRUE(centre);
  WireCommand first{};
  first.sequence_number = 1;
  first.stamp_ns = 1000;
  first.target_speed_mps = 0.6;
  first.target_gap_m = 1.2;
  WireCommand second = first;
  second.sequence_number = 2;
  second.stamp_ns = 2000;
  second.target_speed_mps = 1.0;
  ASSERT_TRUE(centre->Write(first).ok());
  ASSERT_TRUE(centre->Write(second).ok());
  WireEvent e{};
  e.truck_id = 0;
  e.stamp_ns = 1500;
  ASSERT_TRUE(centre->Write(e).ok());

  auto late = MakeNode();
  ASSERT_TRUE(late);
  std::vector<Received<WireCommand>> commands;
  std::vector<Received<WireEvent>> events;
  ASSERT_TRUE(WaitFor([&] {
    for (auto& r : late->TakeCommands()) {
      commands.push_back(r);
    }
    for (auto& r : late->TakeEvents()) {
      events.push_back(r);
    }
    return !commands.empty() && !events.empty();
  }));
  ASSERT_EQ(commands.size(), 1u);  // keep last 1: only the newest
  EXPECT_EQ(commands[0].data.target_speed_mps, 1.0);
  EXPECT_EQ(events.size(), 1u);
}

TEST(PlatoonNode, BadConfigurationAndDomainAreRefusedWithTheReason) {
  DdsOptions bad_domain;
  bad_domain.domain_id = 300;
  const auto a = PlatoonNode::Create(bad_domain);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("outside 0..232"), std::string::npos);

  DdsOptions missing;
  missing.domain_id = 230;
  missing.config = "/nonexistent/cyclops-dds.xml";
  const auto b = PlatoonNode::Create(missing);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("/nonexistent/cyclops-dds.xml"), std::string::npos);

  DdsOptions broken;
  broken.domain_id = 231;
  broken.config = "<CycloneDDS><Domain><General><NoSuchSetting>1</NoSuchSetting>";
  const auto c = PlatoonNode::Create(broken);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("domain 231"), std::string::npos);
}

}  // namespace
}  // namespace cyclops::comms::platoon

#include "cyclops/comms/platoon/credentials.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "cyclops/comms/platoon/dds_transport.hpp"
#include "dds_test_support.hpp"

namespace cyclops::comms::platoon {
namespace {

namespace fs = std::filesystem;
using testing::MakeNode;
using testing::WaitFor;

// Two platoons' credentials, made once by the shipped script: ours and a stranger's.
class Credentials : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("cyclops-creds-" + std::to_string(::getpid()));
    for (const char* platoon : {"ours", "rogue"}) {
      const std::string command = "bash " CYCLOPS_SOURCE_DIR "/scripts/platoon-credentials.sh " +
                                  (root_ / platoon).string() + " 2 >/dev/null";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static std::shared_ptr<const PlatoonCredentials> Load(const char* platoon, const char* self) {
    auto c = PlatoonCredentials::Load((root_ / platoon).string(), self);
    EXPECT_TRUE(c.ok()) << c.status().message();
    return c.ok() ? *c : nullptr;
  }
  static fs::path root_;
};
fs::path Credentials::root_;

WireState SomeState(std::uint32_t id) {
  truck::PlatoonState s;
  s.truck_id = id;
  s.sequence = 3;
  s.speed_mps = 0.9;
  return ToWire(s, 12345);
}

TEST_F(Credentials, LoadsEveryCertificateTheCaSigned) {
  const auto c = Load("ours", "FV1");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->known(), (std::vector<std::string>{"FV1", "FV2", "LV", "center"}));
}

TEST_F(Credentials, ATruckSignsItsOwnStateOnly) {
  const auto fv1 = Load("ours", "FV1");
  const auto fv2 = Load("ours", "FV2");
  WireState s = SomeState(1);
  SignInPlace(*fv1, s);
  EXPECT_TRUE(Authentic(*fv2, s));
  WireState tampered = s;
  tampered.speed_mps = 1.4;
  EXPECT_FALSE(Authentic(*fv2, tampered));
  WireState posing = SomeState(0);  // FV1 claiming to be the leader
  SignInPlace(*fv1, posing);
  EXPECT_FALSE(Authentic(*fv2, posing));
}

TEST_F(Credentials, OnlyTheCentreSignsCommands) {
  const auto centre = Load("ours", "center");
  const auto lv = Load("ours", "LV");
  const auto stranger = Load("rogue", "center");
  truck::CenterCommand c;
  c.emergency_stop = true;
  WireCommand genuine = ToWire(c, "cyclops-center", 99);
  SignInPlace(*centre, genuine);
  EXPECT_TRUE(Authentic(*lv, genuine));
  WireCommand forged = ToWire(c, "cyclops-center", 99);
  SignInPlace(*stranger, forged);
  EXPECT_FALSE(Authentic(*lv, forged));
  WireCommand from_a_truck = ToWire(c, "LV", 99);
  SignInPlace(*lv, from_a_truck);
  EXPECT_FALSE(Authentic(*lv, from_a_truck));
  // A state's signature does not pass for a command's.
  WireState s = SomeState(0);
  SignInPlace(*centre, s);
  WireCommand unsigned_command = ToWire(c, "cyclops-center", 99);
  std::memcpy(unsigned_command.signature, s.signature, sizeof s.signature);
  EXPECT_FALSE(Authentic(*lv, unsigned_command));
}

TEST_F(Credentials, RefusesACertificateFromAnotherCaOrAMissingKey) {
  const fs::path mixed = root_ / "mixed";
  fs::create_directories(mixed);
  for (const char* f : {"ca.pem", "LV.pem", "LV.key"}) {
    fs::copy_file(root_ / "ours" / f, mixed / f, fs::copy_options::overwrite_existing);
  }
  fs::copy_file(root_ / "rogue" / "center.pem", mixed / "center.pem",
                fs::copy_options::overwrite_existing);
  const auto refused = PlatoonCredentials::Load(mixed.string(), "LV");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("center.pem: not signed by"), std::string::npos)
      << refused.status().message();
  const auto no_key = PlatoonCredentials::Load((root_ / "ours").string(), "FV7");
  ASSERT_FALSE(no_key.ok());
  EXPECT_NE(no_key.status().message().find("FV7.key"), std::string::npos);
}

TEST_F(Credentials, AStrangerOnTheNetworkCanNeitherStopNorMoveATruck) {
  auto centre_node = MakeNode();
  auto rogue_node = MakeNode();
  auto lv_node = MakeNode();
  ASSERT_TRUE(centre_node && rogue_node && lv_node);
  struct Fixed final : Clock {
    TimePoint Now() const override { return TimePoint(std::chrono::seconds(1)); }
  } clock;
  DdsPlatoonTransport lv(*lv_node, clock, 0, Load("ours", "LV"));
  ASSERT_TRUE(WaitFor([&] {
    return rogue_node->matched().command_readers >= 1 &&
           centre_node->matched().command_readers >= 1;
  }));
  truck::CenterCommand stop;
  stop.emergency_stop = true;
  // The stranger: unsigned, then signed with its own platoon's centre key, then as a truck.
  WireCommand forged = ToWire(stop, "cyclops-center", WallClockNs());
  ASSERT_TRUE(rogue_node->Write(forged).ok());
  WireCommand signed_by_stranger = ToWire(stop, "cyclops-center", WallClockNs());
  SignInPlace(*Load("rogue", "center"), signed_by_stranger);
  ASSERT_TRUE(rogue_node->Write(signed_by_stranger).ok());
  WireState fake_predecessor = SomeState(1);
  fake_predecessor.stamp_ns = WallClockNs();
  SignInPlace(*Load("rogue", "FV1"), fake_predecessor);
  ASSERT_TRUE(rogue_node->Write(fake_predecessor).ok());
  std::vector<truck::PlatoonMessage> heard;
  ASSERT_TRUE(WaitFor([&] {
    for (auto& m : lv.Receive()) {
      heard.push_back(m);
    }
    return lv.counters().unauthenticated >= 2;  // the two commands; the state may be lost
  }));
  EXPECT_TRUE(heard.empty());
  EXPECT_NE(lv.last_rejection().find("not signed by"), std::string::npos);

  // The genuine centre can.
  WireCommand genuine = ToWire(stop, "cyclops-center", WallClockNs());
  SignInPlace(*Load("ours", "center"), genuine);
  ASSERT_TRUE(centre_node->Write(genuine).ok());
  ASSERT_TRUE(WaitFor([&] {
    for (auto& m : lv.Receive()) {
      heard.push_back(m);
    }
    return !heard.empty();
  }));
  const auto* command = std::get_if<truck::CenterCommand>(&heard.front());
  ASSERT_NE(command, nullptr);
  EXPECT_TRUE(command->emergency_stop);
}

}  // namespace
}  // namespace cyclops::comms::platoon

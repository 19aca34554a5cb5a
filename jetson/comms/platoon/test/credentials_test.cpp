#include "cyclops/comms/platoon/credentials.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "cyclops/comms/platoon/dds_transport.hpp"

namespace cyclops::comms::platoon {
namespace {

namespace fs = std::filesystem;

// Two platoons' credentials, made once by the shipped script: ours and a stranger's.
class Credentials : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("cyclops-creds-" + std::to_string(::getpid()));
    for (const char* platoon : {"ours", "rogue"}) {
      const std::string command = "bash " CYCLOPS_SOURCE_DIR "/scripts/platoon-credentials.sh " +
                                  (root_ / platoon).string() + " >/dev/null";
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
  PlatoonState s;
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

TEST_F(Credentials, AnEventIsItsTrucksToo) {
  const auto fv1 = Load("ours", "FV1");
  const auto centre = Load("ours", "center");
  PlatoonState now;
  now.truck_id = 1;
  now.mode = Mode::kDegraded;
  WireEvent e = ModeChangeEvent(1, 4, 777, Mode::kNormal, now);
  SignInPlace(*fv1, e);
  EXPECT_TRUE(Authentic(*centre, e));
  WireEvent posing = ModeChangeEvent(2, 4, 777, Mode::kNormal, now);
  SignInPlace(*fv1, posing);
  EXPECT_FALSE(Authentic(*centre, posing));
  // A state's signature does not pass for an event's.
  WireState s = SomeState(1);
  SignInPlace(*fv1, s);
  WireEvent copied = ModeChangeEvent(1, 4, 777, Mode::kNormal, now);
  std::memcpy(copied.signature, s.signature, sizeof s.signature);
  EXPECT_FALSE(Authentic(*centre, copied));
}

TEST_F(Credentials, RefusesACertificateFromAnotherCaOrAMissingKey) {
  const fs::path mixed = root_ / "mixed";
  fs::create_directories(mixed);
  for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s", "LV.pem",
                        "LV.key", "LV.permissions.p7s"}) {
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
  EXPECT_NE(no_key.status().message().find("FV7.pem: cannot be read"), std::string::npos)
      << no_key.status().message();
}

}  // namespace
}  // namespace cyclops::comms::platoon

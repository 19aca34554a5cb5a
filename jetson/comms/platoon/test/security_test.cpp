// DDS Security on the platoon, with Debian's plugins and credentials the shipped script makes:
// who can join, who can command, who can speak for whom, what crosses the wire.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "dds_test_support.hpp"

namespace cyclops::comms::platoon {
namespace {

namespace fs = std::filesystem;
using testing::TestDomain;

// Platoons' credentials, made once by the shipped script: ours (with a spare member, FV9),
// a stranger's (another CA), and ours again with protection NONE (the capture's control).
// Each member runs in a process of its own (security_member): Cyclone takes one DDS Security
// identity a domain and process.
class Security : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("cyclops-security-" + std::to_string(::getpid()));
    for (const auto& [platoon, options] :
         {std::pair{"ours", "--member FV9"}, std::pair{"rogue", ""},
          std::pair{"clear", "--protection NONE"}}) {
      const std::string command = "bash " CYCLOPS_SOURCE_DIR "/scripts/platoon-credentials.sh " +
                                  (root_ / platoon).string() + " " + options + " >/dev/null";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // A member's command line: `who` is "platoon/self" or "open".
  static std::string Member(const std::string& who, const std::string& action, double seconds = 2.0,
                            const std::string& options = "") {
    std::string line = std::string(CYCLOPS_SECURITY_MEMBER) + " --domain " +
                       std::to_string(TestDomain().domain_id) + " --seconds " +
                       std::to_string(seconds);
    if (who == "open") {
      line += " --open";
    } else {
      const auto slash = who.find('/');
      line += " --credentials " + (root_ / who.substr(0, slash)).string() + " --self " +
              who.substr(slash + 1);
    }
    return line + " " + options + " " + action;
  }
  // Runs the members side by side; each one's output, in order.
  static std::vector<std::string> Together(const std::vector<std::string>& members) {
    std::string script;
    for (std::size_t i = 0; i < members.size(); ++i) {
      script += members[i] + " >" + Out(i) + " 2>&1 & ";
    }
    script += "wait";
    EXPECT_EQ(std::system(script.c_str()), 0);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < members.size(); ++i) {
      std::ifstream in(Out(i));
      out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return out;
  }
  static std::string One(const std::string& member) { return Together({member}).front(); }
  // The number after `key` in a member's output.
  static long long Count(const std::string& out, const std::string& key) {
    const auto at = out.find(key + " ");
    return at == std::string::npos ? -1 : std::atoll(out.c_str() + at + key.size() + 1);
  }
  // FV9's certificate issued again by our identity CA, valid for `days` (negative: expired).
  static bool ReissueFv9(int days) {
    const std::string command =
        "cd " + (root_ / "ours").string() +
        " && openssl req -new -key FV9.key -subj /C=NL/O=Cyclops/CN=FV9 -out FV9.csr 2>/dev/null"
        " && openssl x509 -req -in FV9.csr -CA identity_ca.pem -CAkey identity_ca.key"
        " -CAcreateserial -days " +
        std::to_string(days) + " -sha256 -out FV9.pem 2>/dev/null && rm -f FV9.csr";
    return std::system(command.c_str()) == 0;
  }
  static std::string Out(std::size_t i) {
    return (root_ / ("member" + std::to_string(i) + ".out")).string();
  }
  static fs::path root_;
};
fs::path Security::root_;

TEST_F(Security, TheGenuineCentreCommandsAndHearsTheTrucks) {
  const auto out =
      Together({Member("ours/LV", "listen --truck 0", 3.0), Member("ours/center", "command", 3.0),
                Member("ours/FV1", "state --as 1", 3.0)});
  EXPECT_GT(Count(out[0], "estops"), 50) << out[0];
  EXPECT_NE(out[0].find(" 1:"), std::string::npos) << out[0];  // FV1's states, authentic
  EXPECT_EQ(Count(out[0], "unauthenticated"), 0) << out[0];
  EXPECT_EQ(Count(out[1], "failed"), 0) << out[1];
}

TEST_F(Security, AParticipantWithoutCredentialsNeitherHearsNorCommands) {
  const auto out =
      Together({Member("ours/LV", "listen --truck 0", 3.0), Member("open", "command", 3.0),
                Member("ours/FV1", "state --as 1", 3.0), Member("open", "overhear", 3.0)});
  EXPECT_EQ(Count(out[0], "estops"), 0) << out[0];
  EXPECT_NE(out[0].find(" 1:"), std::string::npos) << out[0];  // the platoon still works
  EXPECT_EQ(Count(out[3], "overheard"), 0) << out[3];
}

TEST_F(Security, ACertificateFromAnotherCaIsRefused) {
  const auto out =
      Together({Member("ours/LV", "listen --truck 0", 3.0), Member("rogue/center", "command", 3.0),
                Member("rogue/LV", "overhear", 3.0), Member("ours/center", "create", 3.0)});
  EXPECT_EQ(Count(out[0], "estops"), 0) << out[0];
  EXPECT_EQ(Count(out[2], "overheard"), 0) << out[2];
}

TEST_F(Security, AGenuineTruckMayNotWriteTheCentresCommands) {
  const std::string out = One(Member("ours/FV1", "create --any-writer"));
  EXPECT_NE(out.find("writer on rt/cyclops/platoon_command: Not Allowed By Security"),
            std::string::npos)
      << out;
  EXPECT_NE(One(Member("ours/FV1", "create")).find("created"), std::string::npos);
}

TEST_F(Security, AGenuineTruckCannotSpeakForAnother) {
  // FV1, a member in good standing, writes states claiming to be the leader, signed with its
  // own key (it has no other), beside its own.
  const auto out =
      Together({Member("ours/FV2", "listen --truck 2", 3.0),
                Member("ours/FV1", "state --as 0", 3.0), Member("ours/LV", "create", 3.0)});
  EXPECT_GT(Count(out[0], "unauthenticated"), 50) << out[0];
  EXPECT_EQ(out[0].find(" 0:"), std::string::npos) << out[0];  // none taken for the leader's
}

TEST_F(Security, AnExpiredCertificateIsRefused) {
  // FV9's identity again, expired a day ago.
  ASSERT_TRUE(ReissueFv9(-1));
  // Our programs refuse to start on it; a stranger's program that hands it to Cyclone as it is
  // gets no participant either.
  const std::string ours = One(Member("ours/FV9", "create"));
  EXPECT_NE(ours.find("refused: credentials: "), std::string::npos) << ours;
  EXPECT_NE(ours.find("(certificate has expired)"), std::string::npos) << ours;
  const std::string dds = One(Member("ours/FV9", "create", 2.0, "--dds-only"));
  EXPECT_NE(dds.find("refused: dds: participant (DDS Security refused"), std::string::npos) << dds;
}

TEST_F(Security, AMemberLeftOutOfThePermissionsIsRefused) {
  // Revoked by omission: FV9 keeps a valid identity, but the permissions it holds grant
  // nothing to its name (FV1's, signed as they are).
  const fs::path dir = root_ / "ours";
  ASSERT_TRUE(ReissueFv9(30));
  EXPECT_NE(One(Member("ours/FV9", "create")).find("created"), std::string::npos);
  fs::copy_file(dir / "FV1.permissions.p7s", dir / "FV9.permissions.p7s",
                fs::copy_options::overwrite_existing);
  const std::string out = One(Member("ours/FV9", "create"));
  EXPECT_NE(out.find("refused: dds: participant (DDS Security refused"), std::string::npos) << out;
}

// Everything a node sends on the loopback interface while `work` runs, through a packet
// socket (root only: CAP_NET_RAW).
class Capture {
 public:
  Capture() {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) {
      return;
    }
    sockaddr_ll where{};
    where.sll_family = AF_PACKET;
    where.sll_protocol = htons(ETH_P_ALL);
    where.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    timeval timeout{0, 20'000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] {
      std::vector<std::uint8_t> frame(65536);
      while (!stop_) {
        const ssize_t n = ::recv(fd_, frame.data(), frame.size(), 0);
        if (n > 0) {
          bytes_.insert(bytes_.end(), frame.begin(), frame.begin() + n);
        }
      }
    });
  }
  ~Capture() {
    stop_ = true;
    if (thread_.joinable()) {
      thread_.join();
    }
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  bool ok() const { return fd_ >= 0; }
  // Stops capturing; true if `pattern` was anywhere in what crossed.
  bool Saw(std::span<const std::uint8_t> pattern) {
    if (!thread_.joinable()) {
      return false;
    }
    stop_ = true;
    thread_.join();
    return std::search(bytes_.begin(), bytes_.end(), pattern.begin(), pattern.end()) !=
           bytes_.end();
  }
  std::size_t captured() const { return bytes_.size(); }

 private:
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::vector<std::uint8_t> bytes_;
};

// Whether a state's or a command's speed (kMarker in security_member) crossed the loopback
// interface as its bytes lie in a sample, while the members of `platoon` talked.
bool CrossesInClear(const std::string& platoon) {
  constexpr double kMarker = 1.2345678901234567;
  std::array<std::uint8_t, sizeof kMarker> pattern{};
  std::memcpy(pattern.data(), &kMarker, sizeof kMarker);
  Capture capture;
  const auto out = Security::Together({Security::Member(platoon + "/LV", "listen --truck 0"),
                                       Security::Member(platoon + "/center", "command"),
                                       Security::Member(platoon + "/FV1", "state --as 1")});
  EXPECT_GT(Security::Count(out[0], "estops"), 50) << out[0];
  const bool saw = capture.Saw(pattern);
  EXPECT_GT(capture.captured(), 0u);
  return saw;
}

TEST_F(Security, NoStateOrCommandCrossesTheWireInClearTextWithEncryptionOn) {
  if (Capture probe; !probe.ok()) {
    GTEST_SKIP() << "capturing loopback traffic needs CAP_NET_RAW (root)";
  }
  EXPECT_TRUE(CrossesInClear("clear"));  // the check sees a payload when it is there
  EXPECT_FALSE(CrossesInClear("ours"));
}

}  // namespace
}  // namespace cyclops::comms::platoon

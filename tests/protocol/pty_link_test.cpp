// The Jetson link, through the real libserialport driver, against the firmware core's host
// build (cyclops-opencr-host) on a pty: the path a truck runs, with a pty for the cable.
// libserialport opens the pty with the test shim (tests/support/pty_shim.c) preloaded.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <thread>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/drivers/serial_port.hpp"

extern char** environ;

namespace cyclops {
namespace {

using std::chrono::milliseconds;

class VirtualOpencr {
 public:
  explicit VirtualOpencr(const std::string& link) : link_(link) {
    unlink(link.c_str());
    const char* argv[] = {CYCLOPS_OPENCR_HOST, "--link", link.c_str(), "--truck-id", "2", nullptr};
    EXPECT_EQ(posix_spawn(&pid_, CYCLOPS_OPENCR_HOST, nullptr, nullptr,
                          const_cast<char* const*>(argv), environ),
              0);
    for (int i = 0; i < 200 && access(link.c_str(), F_OK) != 0; ++i) {
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  ~VirtualOpencr() { Kill(); }
  VirtualOpencr(const VirtualOpencr&) = delete;
  VirtualOpencr& operator=(const VirtualOpencr&) = delete;

  void Kill() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = 0;
      unlink(link_.c_str());
    }
  }

 private:
  std::string link_;
  pid_t pid_ = 0;
};

// Polls the link until `done` or `timeout`; returns whether `done` held.
template <class Done>
bool PollUntil(comms::OpencrLink& link, milliseconds timeout, Done&& done) {
  SteadyClock clock;
  const TimePoint end = clock.Now() + timeout;
  while (clock.Now() < end) {
    link.Poll(milliseconds(2));
    if (done()) {
      return true;
    }
  }
  return false;
}

TEST(PtyLink, HandshakesDrivesAndFailsSafeOverARealSerialStack) {
  const std::string path = ::testing::TempDir() + "cyclops-pty-link-" + std::to_string(getpid());
  VirtualOpencr opencr(path);
  auto port = drivers::SerialPort::Open(path);
  ASSERT_TRUE(port.ok()) << port.status().message();
  SteadyClock clock;
  comms::OpencrLinkConfig config;
  config.expected_truck_id = 2;
  comms::OpencrLink link(**port, clock, config);

  ASSERT_TRUE(PollUntil(link, milliseconds(3000), [&] {
    return link.state() == comms::LinkState::kConnected;
  })) << link.status_message();
  EXPECT_EQ(link.firmware()->truck_id, 2u);
  EXPECT_EQ(link.firmware()->schema_hash, link::kSchemaHash);

  // Drive at 0.8 m/s for a second: the bench plant answers through the encoder.
  ASSERT_TRUE(link.Arm());
  const TimePoint drive_end = clock.Now() + milliseconds(1000);
  while (clock.Now() < drive_end) {
    link.SetDriveSetpoint(0.8f, 0.1f);
    link.Poll(milliseconds(2));
  }
  ASSERT_TRUE(link.telemetry().has_value());
  const cyclops_link_Telemetry& t = link.telemetry()->message;
  EXPECT_EQ(t.mode, cyclops_link_Mode_MODE_ARMED);
  EXPECT_GT(t.speed_mps, 0.6f);
  EXPECT_GT(t.esc_pulse_us, 1600u);
  EXPECT_GT(t.servo_pulse_us, 1480u);
  const comms::LinkStatistics stats = link.statistics();
  EXPECT_GE(stats.commands_sent, 45u);
  EXPECT_GE(stats.commands_acknowledged, 40u);
  EXPECT_EQ(stats.local.crc_errors + stats.local.cobs_errors, 0u);

  // The Jetson goes silent: the firmware's watchdog trips and telemetry says so.
  link.ReleaseDrive();
  ASSERT_TRUE(PollUntil(link, milliseconds(500), [&] {
    return link.telemetry()->message.mode == cyclops_link_Mode_MODE_FAILSAFE;
  }));
  ASSERT_TRUE(PollUntil(link, milliseconds(1000), [&] {
    return link.telemetry()->message.mode == cyclops_link_Mode_MODE_DISARMED;
  }));
  EXPECT_EQ(link.telemetry()->message.esc_pulse_us, 1500u);
  EXPECT_TRUE(link.telemetry()->message.faults & cyclops_link_Fault_FAULT_WATCHDOG_TRIPPED);

  // The firmware dies: the Jetson declares the link lost.
  opencr.Kill();
  EXPECT_TRUE(
      PollUntil(link, milliseconds(1000), [&] { return link.state() == comms::LinkState::kLost; }));
}

}  // namespace
}  // namespace cyclops

// cyclops-rplidar-emu as a process on a pty, read through the real serial stack (libserialport,
// with the test shim preloaded) and the driver: the path a truck runs, with a pty for the USB
// adapter. Scenes, faults, a protection stop and an unplug.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "cyclops/drivers/rplidar.hpp"
#include "cyclops/drivers/serial_port.hpp"

namespace cyclops::drivers {
namespace {

using std::chrono::milliseconds;

constexpr double kDegToRad = std::numbers::pi / 180.0;

class Emulator {
 public:
  Emulator(const std::string& link, std::vector<std::string> args) : link_(link) {
    unlink(link.c_str());
    args.insert(args.begin(), {CYCLOPS_RPLIDAR_EMU, "--link", link, "--spinup-ms", "100"});
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (std::string& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid_, CYCLOPS_RPLIDAR_EMU, nullptr, nullptr, argv.data(), environ), 0);
    for (int i = 0; i < 300 && access(link.c_str(), F_OK) != 0; ++i) {
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  ~Emulator() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
    unlink(link_.c_str());
  }
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

 private:
  std::string link_;
  pid_t pid_ = 0;
};

std::string LinkPath(const char* name) {
  return ::testing::TempDir() + "cyclops-rplidar-" + name + "-" + std::to_string(getpid());
}

struct Session {
  std::unique_ptr<SerialPort> port;
  std::unique_ptr<Rplidar> lidar;
  std::vector<RplidarRevolution> revolutions;
  std::vector<RplidarState> states;  // each change
  std::vector<std::string> reasons;  // each change

  std::string History() const {
    std::string out;
    for (const std::string& r : reasons) {
      out += "\n  " + r;
    }
    return out;
  }

  // Polls every 2 ms until `done` or `timeout`; returns whether `done` held.
  bool PollUntil(milliseconds timeout, const std::function<bool()>& done) {
    const SteadyClock clock;
    const TimePoint end = clock.Now() + timeout;
    while (clock.Now() < end) {
      lidar->Poll();
      if (states.empty() || states.back() != lidar->state()) {
        states.push_back(lidar->state());
      }
      if (reasons.empty() || reasons.back() != lidar->reason()) {
        reasons.push_back(lidar->reason());
      }
      for (RplidarRevolution& r : lidar->TakeRevolutions()) {
        revolutions.push_back(std::move(r));
      }
      if (done()) {
        return true;
      }
      std::this_thread::sleep_for(milliseconds(2));
    }
    return false;
  }
};

const SteadyClock kClock;

Session Open(const std::string& link, RplidarConfig config = {}) {
  Session s;
  SerialOptions serial;
  serial.baud_rate = 256000;  // the A3's
  auto port = SerialPort::Open(link, serial, &kClock);
  EXPECT_TRUE(port.ok()) << port.status().message();
  if (!port.ok()) {
    return s;
  }
  s.port = std::move(port).value();
  config.reset_settle = milliseconds(200);
  auto lidar = Rplidar::Create(*s.port, kClock, config);
  EXPECT_TRUE(lidar.ok()) << lidar.status().message();
  s.lidar = std::move(lidar).value();
  return s;
}

// Beam of a robot angle on the default grid (-pi, 0.225 degrees).
std::size_t Beam(double robot_deg) {
  return static_cast<std::size_t>(std::lround((robot_deg + 180.0) / 0.225)) % 1600;
}

std::size_t CountNear(const std::vector<RplidarRevolution>& revolutions, double robot_deg,
                      float range_m, float tolerance_m) {
  return static_cast<std::size_t>(
      std::count_if(revolutions.begin(), revolutions.end(), [&](const RplidarRevolution& r) {
        const float v = r.ranges_m[Beam(robot_deg)];
        return !std::isnan(v) && std::fabs(v - range_m) < tolerance_m;
      }));
}

TEST(RplidarEmulatorProgram, HelpDescribesItAndExitsCleanly) {
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
  std::string program = CYCLOPS_RPLIDAR_EMU;
  std::string help = "--help";
  char* argv[] = {program.data(), help.data(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, CYCLOPS_RPLIDAR_EMU, &quiet, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&quiet);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(RplidarEmulatorProgram, TheBoxAheadArrivesThroughTheSerialStack) {
  const std::string link = LinkPath("box");
  Emulator emu(
      link, {"--scene", "box", "--box-distance-m", "1.5", "--box-width-m", "0.3", "--seed", "5"});
  Session s = Open(link);
  ASSERT_TRUE(s.lidar);
  ASSERT_TRUE(s.PollUntil(milliseconds(5000), [&] { return s.revolutions.size() >= 8; }))
      << s.History();
  EXPECT_EQ(s.lidar->state(), RplidarState::kScanning);
  ASSERT_TRUE(s.lidar->device_info());
  EXPECT_EQ(s.lidar->device_info()->model, 0x31);
  EXPECT_EQ(s.lidar->scan_data_type(), rplidar::DataType::kLegacyCapsule);
  // The face 1.5 m ahead, 0.3 m wide: +-5.7 degrees; nothing else in the scene.
  EXPECT_EQ(CountNear(s.revolutions, 0.0, 1.5F, 0.02F), s.revolutions.size());
  EXPECT_EQ(
      CountNear(s.revolutions, 4.0, 1.5F / static_cast<float>(std::cos(4.0 * kDegToRad)), 0.02F),
      s.revolutions.size());
  for (const RplidarRevolution& r : s.revolutions) {
    EXPECT_TRUE(std::isnan(r.ranges_m[Beam(8.0)]));
    EXPECT_TRUE(std::isnan(r.ranges_m[Beam(90.0)]));
    EXPECT_TRUE(std::isnan(r.ranges_m[Beam(180.0)]));
    EXPECT_GE(r.returns, 40u);  // 11.4 degrees of face at 0.225
  }
  const RplidarCounters c = s.lidar->counters();
  EXPECT_EQ(c.checksum_errors + c.bytes_resynced + c.packets_out_of_order + c.capsule_gaps, 0u);
}

struct FaultCase {
  const char* name;
  RplidarScanMode mode;
  std::uint8_t working_mode;
};

class RplidarEmulatorFaults : public ::testing::TestWithParam<FaultCase> {};

TEST_P(RplidarEmulatorFaults, BadPacketsAreCountedAndSkippedAndRevolutionsKeepComing) {
  const std::string link = LinkPath(GetParam().name);
  Emulator emu(link, {"--scene", "box", "--box-distance-m", "2.0", "--wall-radius-m", "4.0",
                      "--corrupt-every", "45", "--truncate-every", "70", "--reorder-every", "55",
                      "--garbage-every", "40", "--seed", "9"});
  RplidarConfig config;
  config.scan_mode = GetParam().mode;
  config.express_working_mode = GetParam().working_mode;
  Session s = Open(link, config);
  ASSERT_TRUE(s.lidar);
  ASSERT_TRUE(s.PollUntil(milliseconds(6000), [&] { return s.revolutions.size() >= 12; }))
      << s.History();
  const RplidarCounters c = s.lidar->counters();
  EXPECT_GT(c.checksum_errors + c.check_bit_errors, 0u);
  EXPECT_GT(c.resyncs, 0u);
  EXPECT_GT(c.packets_out_of_order + c.capsule_gaps, 0u);
  EXPECT_EQ(c.restarts, 0u) << s.History();
  // What got through is where the scene is: the face 2 m ahead (+-2.9 degrees), the wall at
  // 4 m to the left. A fault costs a packet or two, a capsule 7.2 degrees, so some beams of
  // each revolution are empty; none is wrong.
  std::size_t face = 0;
  std::size_t wall = 0;
  std::size_t wrong = 0;
  for (int step = -9; step <= 9; ++step) {
    const double deg = 0.225 * step;
    face +=
        CountNear(s.revolutions, deg, 2.0F / static_cast<float>(std::cos(deg * kDegToRad)), 0.03F);
  }
  for (int step = 200; step <= 600; ++step) {  // 45 to 135 degrees
    const double deg = 0.225 * step;
    wall += CountNear(s.revolutions, deg, 4.0F, 0.03F);
    for (const RplidarRevolution& r : s.revolutions) {
      const float v = r.ranges_m[Beam(deg)];
      wrong += !std::isnan(v) && std::fabs(v - 4.0F) >= 0.03F ? 1U : 0U;
    }
  }
  const double revolutions = static_cast<double>(s.revolutions.size());
  EXPECT_GT(static_cast<double>(face) / (19.0 * revolutions), 0.7);
  EXPECT_GT(static_cast<double>(wall) / (401.0 * revolutions), 0.7);
  EXPECT_LT(static_cast<double>(wrong) / (401.0 * revolutions), 0.005);
}

INSTANTIATE_TEST_SUITE_P(Formats, RplidarEmulatorFaults,
                         ::testing::Values(FaultCase{"standard", RplidarScanMode::kStandard, 0},
                                           FaultCase{"legacy", RplidarScanMode::kExpress, 0},
                                           FaultCase{"dense", RplidarScanMode::kExpress, 1}),
                         [](const ::testing::TestParamInfo<FaultCase>& p) {
                           return std::string(p.param.name);
                         });

TEST(RplidarEmulatorProgram, AnUnplugIsSurvived) {
  const std::string link = LinkPath("unplug");
  Emulator emu(link, {"--scene", "box", "--unplug-at", "1.2", "--replug-after", "0.5"});
  Session s = Open(link);
  ASSERT_TRUE(s.lidar);
  ASSERT_TRUE(s.PollUntil(milliseconds(3000), [&] {
    return s.lidar->state() == RplidarState::kDisconnected;
  })) << s.History();
  const std::size_t before = s.revolutions.size();
  EXPECT_GE(before, 3u);
  ASSERT_TRUE(s.PollUntil(milliseconds(5000), [&] {
    return s.lidar->state() == RplidarState::kScanning && s.revolutions.size() >= before + 3;
  })) << s.History();
  EXPECT_EQ(s.lidar->counters().disconnects, 1u);
  EXPECT_EQ(s.port->reconnects(), 1u);
  // Scanning, then unplugged, then scanning again.
  const auto scanning = std::find(s.states.begin(), s.states.end(), RplidarState::kScanning);
  const auto gone = std::find(scanning, s.states.end(), RplidarState::kDisconnected);
  ASSERT_NE(gone, s.states.end());
  EXPECT_NE(std::find(gone, s.states.end(), RplidarState::kScanning), s.states.end());
  EXPECT_EQ(CountNear({s.revolutions.begin() + static_cast<long>(before), s.revolutions.end()}, 0.0,
                      1.0F, 0.02F),
            s.revolutions.size() - before);
}

TEST(RplidarEmulatorProgram, AProtectionStopIsLeftByAReset) {
  const std::string link = LinkPath("health");
  Emulator emu(link, {"--scene", "box", "--health", "error", "--health-error-code", "33"});
  Session s = Open(link);
  ASSERT_TRUE(s.lidar);
  ASSERT_TRUE(s.PollUntil(milliseconds(5000), [&] { return s.revolutions.size() >= 3; }))
      << s.History();
  EXPECT_NE(std::find(s.states.begin(), s.states.end(), RplidarState::kHealthError),
            s.states.end());
  EXPECT_EQ(s.lidar->state(), RplidarState::kScanning);
  EXPECT_EQ(s.lidar->counters().resets, 1u);
}

TEST(RplidarEmulatorProgram, PlaysACsvRecordingInStandardMode) {
  const std::string csv =
      ::testing::TempDir() + "cyclops-rplidar-" + std::to_string(getpid()) + ".csv";
  {
    std::ofstream out(csv);
    out << "revolution,angle_deg,range_m,quality\n";
    for (int revolution = 0; revolution < 2; ++revolution) {
      for (int deg = 0; deg < 360; ++deg) {
        // Device 180 is straight ahead on the trucks; the second revolution moves it closer.
        const double range = std::abs(deg - 180) <= 5 ? 0.8 - 0.1 * revolution : 2.5;
        out << revolution << "," << deg << "," << range << "," << (deg == 90 ? 0 : 30) << "\n";
      }
    }
  }
  const std::string link = LinkPath("csv");
  Emulator emu(link, {"--csv", csv, "--range-noise-m", "0"});
  RplidarConfig config;
  config.scan_mode = RplidarScanMode::kStandard;
  Session s = Open(link, config);
  ASSERT_TRUE(s.lidar);
  ASSERT_TRUE(s.PollUntil(milliseconds(5000), [&] { return s.revolutions.size() >= 6; }))
      << s.History();
  std::size_t near = 0;
  std::size_t nearer = 0;
  for (const RplidarRevolution& r : s.revolutions) {
    const float ahead = r.ranges_m[Beam(0.0)];
    near += std::fabs(ahead - 0.8F) < 0.002F ? 1U : 0U;
    nearer += std::fabs(ahead - 0.7F) < 0.002F ? 1U : 0U;
    EXPECT_NEAR(r.ranges_m[Beam(-45.0)], 2.5F, 0.002F);
    EXPECT_TRUE(std::isnan(r.ranges_m[Beam(90.0)]));  // device 90: quality 0
  }
  // The two recorded revolutions take turns.
  EXPECT_GE(near, 2u);
  EXPECT_GE(nearer, 2u);
  EXPECT_EQ(near + nearer, s.revolutions.size());
  unlink(csv.c_str());
}

}  // namespace
}  // namespace cyclops::drivers

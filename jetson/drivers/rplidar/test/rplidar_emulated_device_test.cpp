// The driver against the emulated device in lock step (one manual clock, an in-memory cable):
// every scan format end to end, faults, a protection stop; and the emulator's own behaviour.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cyclops/common/clock.hpp"
#include "cyclops/common/memory_stream.hpp"
#include "cyclops/drivers/rplidar.hpp"
#include "emulated_rplidar.hpp"
#include "scan_source.hpp"

namespace cyclops::drivers {
namespace {

using rplidar::emulator::EmulatedRplidar;
using rplidar::emulator::EmulatorConfig;
using rplidar::emulator::Return;
using rplidar::emulator::ScanFormat;
using std::chrono::milliseconds;

// In the device frame: 1 m over 20 degrees around the device's 180 (straight ahead with the
// trucks' mounting), 2 m everywhere else.
class FaceAhead final : public rplidar::emulator::ScanSource {
 public:
  Return At(std::uint64_t /*revolution*/, double deg) const override {
    return {std::fabs(deg - 180.0) < 10.0 ? 1.0 : 2.0, 40};
  }
};

struct Outcome {
  std::vector<RplidarRevolution> revolutions;
  std::vector<RplidarState> states;  // each change
};

class LockStep {
 public:
  LockStep(const EmulatorConfig& device, const RplidarConfig& driver)
      : device_(device, scene_),
        lidar_(std::move(Rplidar::Create(stream_, clock_, driver).value())) {}

  Outcome For(milliseconds duration) {
    Outcome run;
    const TimePoint end = clock_.Now() + duration;
    while (clock_.Now() < end) {
      clock_.Advance(milliseconds(2));
      device_.Receive(stream_.written, clock_.Now());
      stream_.written.clear();
      device_.Advance(clock_.Now());
      stream_.Feed(device_.TakeOutput());
      lidar_->Poll();
      if (run.states.empty() || run.states.back() != lidar_->state()) {
        run.states.push_back(lidar_->state());
      }
      for (RplidarRevolution& r : lidar_->TakeRevolutions()) {
        run.revolutions.push_back(std::move(r));
      }
    }
    return run;
  }

  Rplidar& lidar() { return *lidar_; }
  EmulatedRplidar& device() { return device_; }

 private:
  FaceAhead scene_;
  ManualClock clock_;
  MemoryStream stream_;
  EmulatedRplidar device_;
  std::unique_ptr<Rplidar> lidar_;
};

double NanFraction(const RplidarRevolution& r) {
  const auto nan =
      std::count_if(r.ranges_m.begin(), r.ranges_m.end(), [](float v) { return std::isnan(v); });
  return static_cast<double>(nan) / static_cast<double>(r.ranges_m.size());
}

struct Format {
  const char* name;
  RplidarScanMode mode;
  std::uint8_t working_mode;
  rplidar::DataType answer;
};

class EveryFormat : public ::testing::TestWithParam<Format> {
 protected:
  RplidarConfig DriverConfig() const {
    RplidarConfig c;
    c.scan_mode = GetParam().mode;
    c.express_working_mode = GetParam().working_mode;
    return c;
  }
};

TEST_P(EveryFormat, RevolutionsShowTheSceneWhereItIs) {
  LockStep world(EmulatorConfig{}, DriverConfig());
  const Outcome run = world.For(milliseconds(1500));
  ASSERT_GE(run.revolutions.size(), 10u);
  EXPECT_EQ(run.states.back(), RplidarState::kScanning) << world.lidar().reason();
  EXPECT_EQ(world.lidar().scan_data_type(), GetParam().answer);
  for (std::size_t i = 1; i < run.revolutions.size(); ++i) {
    const RplidarRevolution& r = run.revolutions[i];
    ASSERT_EQ(r.ranges_m.size(), 1600u);
    // 10 Hz, at 2 ms steps.
    const double period = ToSeconds(r.stamp - run.revolutions[i - 1].stamp);
    EXPECT_NEAR(period, 0.1, 0.006) << i;
    EXPECT_LT(NanFraction(r), 0.01) << i;
    // Straight ahead and across the face: 1 m, 5 mm noise; to the sides and behind: 2 m.
    for (const std::size_t beam : {790u, 800u, 810u}) {
      EXPECT_NEAR(r.ranges_m[beam], 1.0F, 0.025F) << i << " beam " << beam;
    }
    for (const std::size_t beam : {0u, 400u, 1200u}) {
      EXPECT_NEAR(r.ranges_m[beam], 2.0F, 0.025F) << i << " beam " << beam;
    }
    EXPECT_GE(r.measurements, 1590u);
    EXPECT_LE(r.measurements, 1610u);
  }
  const RplidarCounters c = world.lidar().counters();
  EXPECT_EQ(c.checksum_errors + c.check_bit_errors + c.bytes_resynced + c.packets_out_of_order +
                c.capsule_gaps,
            0u);
  EXPECT_EQ(c.restarts, 0u);
}

TEST_P(EveryFormat, FaultsAreCountedAndSkippedAndRevolutionsKeepComing) {
  EmulatorConfig device;
  device.faults = {97, 131, 89, 61};
  LockStep world(device, DriverConfig());
  const Outcome run = world.For(milliseconds(2000));
  ASSERT_GE(run.revolutions.size(), 15u);
  const RplidarCounters c = world.lidar().counters();
  EXPECT_GT(c.checksum_errors + c.check_bit_errors, 0u);
  EXPECT_GT(c.resyncs, 0u);
  EXPECT_GT(c.bytes_resynced, 0u);
  EXPECT_GT(c.packets_out_of_order + c.capsule_gaps, 0u);
  EXPECT_EQ(c.restarts, 0u);
  EXPECT_EQ(world.device().counters().corrupted, world.device().counters().packets / 97);
  std::size_t good = 0;
  std::size_t wrong = 0;
  for (const RplidarRevolution& r : run.revolutions) {
    EXPECT_LT(NanFraction(r), 0.25);
    const float ahead = r.ranges_m[800];
    good += !std::isnan(ahead) && std::fabs(ahead - 1.0F) < 0.025F ? 1U : 0U;
    // What got through is where the scene is (beams at the face's edges may see either).
    for (std::size_t beam = 0; beam < r.ranges_m.size(); ++beam) {
      const double off_deg = std::fabs((static_cast<double>(beam) - 800.0) * 0.225);
      const float v = r.ranges_m[beam];
      if (std::isnan(v) || std::fabs(off_deg - 10.0) < 1.5) {
        continue;
      }
      wrong += std::fabs(v - (off_deg < 10.0 ? 1.0F : 2.0F)) > 0.025F ? 1U : 0U;
    }
  }
  EXPECT_GE(good, run.revolutions.size() * 7 / 10);
  EXPECT_LT(static_cast<double>(wrong),
            0.002 * 1600.0 * static_cast<double>(run.revolutions.size()));
}

INSTANTIATE_TEST_SUITE_P(
    Formats, EveryFormat,
    ::testing::Values(
        Format{"standard", RplidarScanMode::kStandard, 0, rplidar::DataType::kScanNode},
        Format{"legacy", RplidarScanMode::kExpress, 0, rplidar::DataType::kLegacyCapsule},
        Format{"dense", RplidarScanMode::kExpress, 1, rplidar::DataType::kDenseCapsule}),
    [](const ::testing::TestParamInfo<Format>& p) { return std::string(p.param.name); });

TEST(RplidarAgainstTheEmulator, AProtectionStopIsLeftByAReset) {
  EmulatorConfig device;
  device.health = rplidar::HealthStatus::kError;
  device.health_error_code = 0x0021;
  RplidarConfig driver;
  driver.reset_settle = milliseconds(100);
  LockStep world(device, driver);
  const Outcome run = world.For(milliseconds(1500));
  ASSERT_GE(run.states.size(), 3u);
  EXPECT_NE(std::find(run.states.begin(), run.states.end(), RplidarState::kHealthError),
            run.states.end());
  EXPECT_EQ(run.states.back(), RplidarState::kScanning) << world.lidar().reason();
  EXPECT_GE(run.revolutions.size(), 5u);
  EXPECT_EQ(world.lidar().counters().resets, 1u);
  EXPECT_EQ(world.device().counters().resets, 1u);
  EXPECT_EQ(world.lidar().health()->status, rplidar::HealthStatus::kGood);
}

TEST(RplidarAgainstTheEmulator, APowerCycleMidScanIsAStallAndARestart) {
  LockStep world(EmulatorConfig{}, RplidarConfig{});
  ASSERT_EQ(world.For(milliseconds(600)).states.back(), RplidarState::kScanning);
  world.device().PowerCycle();  // the device reboots: silence, motor off
  const Outcome run = world.For(milliseconds(1500));
  EXPECT_NE(std::find(run.states.begin(), run.states.end(), RplidarState::kStalled),
            run.states.end());
  EXPECT_EQ(run.states.back(), RplidarState::kScanning);
  EXPECT_EQ(world.lidar().counters().stalls, 1u);
  EXPECT_FALSE(run.revolutions.empty());
}

// --- the emulator on its own ---

std::vector<std::uint8_t> Exchange(EmulatedRplidar& device,
                                   const std::vector<std::uint8_t>& request, TimePoint now) {
  device.Receive(request, now);
  device.Advance(now);
  return device.TakeOutput();
}

TEST(RplidarEmulator, AnswersInfoHealthAndSampleRate) {
  const FaceAhead scene;
  EmulatorConfig config;
  config.health = rplidar::HealthStatus::kWarning;
  config.health_error_code = 7;
  EmulatedRplidar device(config, scene);
  const TimePoint t{};
  auto info = Exchange(device, rplidar::EncodeRequest(rplidar::Command::kGetInfo), t);
  ASSERT_EQ(info.size(), 7u + 20u);
  EXPECT_EQ(rplidar::DecodeDeviceInfo(std::span(info).subspan(7)), EmulatorConfig::DefaultInfo());
  auto health = Exchange(device, rplidar::EncodeRequest(rplidar::Command::kGetHealth), t);
  EXPECT_EQ(rplidar::DecodeDeviceHealth(std::span(health).subspan(7)),
            (rplidar::DeviceHealth{rplidar::HealthStatus::kWarning, 7}));
  auto rate = Exchange(device, rplidar::EncodeRequest(rplidar::Command::kGetSampleRate), t);
  EXPECT_EQ(rplidar::DecodeSampleRate(std::span(rate).subspan(7)), (rplidar::SampleRate{63, 63}));
}

TEST(RplidarEmulator, StreamsOnlyOnceTheMotorHasSpunUp) {
  const FaceAhead scene;
  EmulatedRplidar device(EmulatorConfig{}, scene);
  TimePoint t{};
  auto announced = Exchange(device, rplidar::EncodeRequest(rplidar::Command::kScan), t);
  EXPECT_EQ(announced.size(), 7u);  // the descriptor, and nothing while the motor stands
  t += milliseconds(500);
  EXPECT_TRUE(Exchange(device, {}, t).empty());
  EXPECT_TRUE(Exchange(device, rplidar::EncodeSetMotorPwmRequest(660), t).empty());
  t += milliseconds(199);
  EXPECT_TRUE(Exchange(device, {}, t).empty());
  t += std::chrono::microseconds(11030);  // 10.03 ms past the spin-up: 161 nodes at 16 kHz
  EXPECT_EQ(Exchange(device, {}, t).size(), 161u * 5u);
  EXPECT_TRUE(Exchange(device, rplidar::EncodeRequest(rplidar::Command::kStop), t).empty());
  t += milliseconds(50);
  EXPECT_TRUE(Exchange(device, {}, t).empty());
}

TEST(RplidarEmulator, AProtectionStopRefusesScansUntilAReset) {
  const FaceAhead scene;
  EmulatorConfig config;
  config.health = rplidar::HealthStatus::kError;
  EmulatedRplidar device(config, scene);
  const TimePoint t{};
  EXPECT_TRUE(Exchange(device, rplidar::EncodeRequest(rplidar::Command::kScan), t).empty());
  const auto banner = Exchange(device, rplidar::EncodeRequest(rplidar::Command::kReset), t);
  EXPECT_EQ(std::string(banner.begin(), banner.begin() + 16), "RP LIDAR System.");
  EXPECT_EQ(device.health(), rplidar::HealthStatus::kGood);
  EXPECT_EQ(Exchange(device, rplidar::EncodeExpressScanRequest(0), t).size(), 7u);
  EXPECT_EQ(device.scanning(), ScanFormat::kLegacy);
  device.PowerCycle();
  EXPECT_EQ(device.health(), rplidar::HealthStatus::kError);  // the fault is the hardware's
}

TEST(RplidarEmulator, TheSeedAloneDecidesTheBytes) {
  const FaceAhead scene;
  auto run = [&](std::uint64_t seed, milliseconds step) {
    EmulatorConfig config;
    config.seed = seed;
    config.faults = {5, 7, 11, 13};
    EmulatedRplidar device(config, scene);
    TimePoint t{};
    std::vector<std::uint8_t> out;
    auto take = [&](const std::vector<std::uint8_t>& request) {
      device.Receive(request, t);
      device.Advance(t);
      const auto bytes = device.TakeOutput();
      out.insert(out.end(), bytes.begin(), bytes.end());
    };
    take(rplidar::EncodeSetMotorPwmRequest(660));
    take(rplidar::EncodeExpressScanRequest(0));
    for (int i = 0; i < 300 / static_cast<int>(step.count()); ++i) {
      t += step;
      take({});
    }
    return out;
  };
  const auto a = run(3, milliseconds(1));
  EXPECT_EQ(a, run(3, milliseconds(3)));  // however the steps fall
  EXPECT_NE(a, run(4, milliseconds(1)));
}

TEST(RplidarCsvScan, ReadsRevolutionsAndTakesTheNearestSample) {
  std::istringstream csv(
      "revolution,angle_deg,range_m,quality\n"
      "# a comment\n"
      "7,0,1.0,40\n"
      "7,90,2.0,40\n"
      "7,180,3.0,0\n"
      "\n"
      "3,10,5.0,10\n");
  auto scan = rplidar::emulator::CsvScan::Parse(csv, "test.csv");
  ASSERT_TRUE(scan.ok()) << scan.status().message();
  EXPECT_EQ(scan->revolutions(), 2u);
  EXPECT_DOUBLE_EQ(scan->At(0, 40.0).range_m, 1.0);
  EXPECT_DOUBLE_EQ(scan->At(0, 50.0).range_m, 2.0);
  EXPECT_DOUBLE_EQ(scan->At(0, 350.0).range_m, 1.0);  // around through 360
  EXPECT_EQ(scan->At(0, 181.0).quality, 0);
  EXPECT_DOUBLE_EQ(scan->At(1, 200.0).range_m, 5.0);  // the second revolution
  EXPECT_DOUBLE_EQ(scan->At(2, 200.0).range_m, 3.0);  // and round again: quality 0
}

TEST(RplidarCsvScan, NamesTheBadLine) {
  for (const auto& [text, why] : std::vector<std::pair<std::string, std::string>>{
           {"0,10,1.0\n", "test.csv:1: expected 4 fields"},
           {"0,10,1.0,40\n0,360,1.0,40\n", "test.csv:2: angle_deg"},
           {"0,10,-1,40\n", "test.csv:1: range_m"},
           {"0,10,1.0,64\n", "test.csv:1: quality"},
           {"x,10,1.0,4\n", "test.csv:1: revolution"},
           {"# nothing\n", "test.csv: no samples"}}) {
    std::istringstream csv(text);
    const auto scan = rplidar::emulator::CsvScan::Parse(csv, "test.csv");
    ASSERT_FALSE(scan.ok()) << text;
    EXPECT_EQ(scan.status().message().rfind(why, 0), 0u) << scan.status().message();
  }
}

}  // namespace
}  // namespace cyclops::drivers

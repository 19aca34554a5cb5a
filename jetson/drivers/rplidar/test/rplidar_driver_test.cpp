// The driver's state machine over an in-memory stream and a manual clock, with the device's
// side scripted byte for byte from the codec's encoders.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cyclops/common/memory_stream.hpp"
#include "cyclops/drivers/rplidar.hpp"

namespace cyclops::drivers {
namespace {

using rplidar::Command;
using rplidar::DataType;
using std::chrono::milliseconds;
using Bytes = std::vector<std::uint8_t>;

template <std::size_t N>
Bytes ToBytes(const std::array<std::uint8_t, N>& a) {
  return {a.begin(), a.end()};
}

Bytes Answer(DataType type, const Bytes& payload = {}) {
  Bytes out = ToBytes(rplidar::EncodeDescriptor(rplidar::DescriptorFor(type)));
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

rplidar::DeviceInfo A3Info() {
  rplidar::DeviceInfo info;
  info.model = 0x31;
  info.firmware_major = 1;
  info.firmware_minor = 29;
  info.hardware = 6;
  return info;
}

// Device angle (clockwise degrees) of sample j of a revolution of `per_rev`, and the range the
// test scene gives it: 1 m straight ahead of the truck (device 180 with the trucks' mounting),
// 2 m elsewhere.
double DeviceDeg(std::size_t j, std::size_t per_rev) {
  return 360.0 * static_cast<double>(j) / static_cast<double>(per_rev);
}
double SceneRangeM(double device_deg) {
  return std::fabs(device_deg - 180.0) < 10.0 ? 1.0 : 2.0;
}

rplidar::ScanNode NodeAt(std::size_t j, std::size_t per_rev) {
  const double deg = DeviceDeg(j, per_rev);
  return {j == 0, 40, static_cast<std::uint16_t>(std::lround(deg * 64.0)),
          static_cast<std::uint16_t>(std::lround(SceneRangeM(deg) * 4000.0))};
}

Bytes NodeBytes(const std::vector<rplidar::ScanNode>& nodes) {
  Bytes out;
  for (const rplidar::ScanNode& n : nodes) {
    const auto b = rplidar::EncodeScanNode(n);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

std::vector<rplidar::ScanNode> Revolution(std::size_t per_rev, std::size_t from = 0) {
  std::vector<rplidar::ScanNode> nodes;
  for (std::size_t j = from; j < per_rev; ++j) {
    nodes.push_back(NodeAt(j, per_rev));
  }
  return nodes;
}

class RplidarDriver : public ::testing::Test {
 protected:
  void SetUp() override { Make({}); }

  void Make(RplidarConfig config) {
    config.scan_mode = RplidarScanMode::kStandard;
    config_ = config;
    auto created = Rplidar::Create(stream_, clock_, config);
    ASSERT_TRUE(created.ok()) << created.status().message();
    lidar_ = std::move(created).value();
  }

  Bytes Written() {
    Bytes out;
    out.swap(stream_.written);
    return out;
  }
  void Feed(const Bytes& bytes) { stream_.Feed(bytes); }
  void Step(milliseconds dt) {
    clock_.Advance(dt);
    lidar_->Poll();
  }

  // Drives the startup to the point where the scan is announced; checks every request.
  void Start(rplidar::DeviceHealth health = {}) {
    lidar_->Poll();
    ASSERT_EQ(Written(), rplidar::EncodeRequest(Command::kStop));
    ASSERT_EQ(lidar_->state(), RplidarState::kProbing);
    Step(milliseconds(10));
    ASSERT_TRUE(Written().empty());  // the STOP is still settling
    Step(milliseconds(10));
    ASSERT_EQ(Written(), rplidar::EncodeRequest(Command::kGetInfo));
    Feed(Answer(DataType::kDeviceInfo, ToBytes(rplidar::EncodeDeviceInfo(A3Info()))));
    Step(milliseconds(2));
    ASSERT_EQ(Written(), rplidar::EncodeRequest(Command::kGetHealth));
    Feed(Answer(DataType::kDeviceHealth, ToBytes(rplidar::EncodeDeviceHealth(health))));
    Step(milliseconds(2));
    ASSERT_EQ(Written(), rplidar::EncodeRequest(Command::kGetSampleRate));
    Feed(Answer(DataType::kSampleRate, ToBytes(rplidar::EncodeSampleRate({250, 62}))));
    Step(milliseconds(2));
    Bytes expected = rplidar::EncodeSetMotorPwmRequest(660);
    const Bytes scan = rplidar::EncodeRequest(Command::kScan);
    expected.insert(expected.end(), scan.begin(), scan.end());
    ASSERT_EQ(Written(), expected);
    ASSERT_EQ(lidar_->state(), RplidarState::kStarting);
    Feed(Answer(DataType::kScanNode));
    Step(milliseconds(2));
    ASSERT_EQ(lidar_->state(), RplidarState::kStarting);
  }

  // Whole revolutions of `per_rev` nodes, after a partial one, fed 10 ms apart in tenths.
  void FeedRevolutions(std::size_t count, std::size_t per_rev) {
    Feed(NodeBytes(Revolution(per_rev, per_rev / 2)));  // a partial turn first
    Step(milliseconds(10));
    for (std::size_t r = 0; r < count; ++r) {
      const auto nodes = Revolution(per_rev);
      for (std::size_t part = 0; part < 10; ++part) {
        Feed(NodeBytes({nodes.begin() + static_cast<long>(part * per_rev / 10),
                        nodes.begin() + static_cast<long>((part + 1) * per_rev / 10)}));
        Step(milliseconds(10));
      }
    }
    // The start of the next ends the last, once the node after it vouches for it.
    Feed(NodeBytes({NodeAt(0, per_rev), NodeAt(1, per_rev)}));
    Step(milliseconds(1));
  }

  MemoryStream stream_;
  ManualClock clock_;
  RplidarConfig config_;
  std::unique_ptr<Rplidar> lidar_;
};

TEST_F(RplidarDriver, StartsUpProbesAndScans) {
  Start();
  EXPECT_EQ(lidar_->device_info(), A3Info());
  EXPECT_EQ(lidar_->health()->status, rplidar::HealthStatus::kGood);
  EXPECT_EQ(lidar_->sample_rate()->standard_us, 250);
  FeedRevolutions(3, 800);
  EXPECT_EQ(lidar_->state(), RplidarState::kScanning);
  EXPECT_NE(lidar_->reason().find("standard nodes"), std::string::npos) << lidar_->reason();
  const std::vector<RplidarRevolution> revolutions = lidar_->TakeRevolutions();
  ASSERT_EQ(revolutions.size(), 3u);  // the partial turn before the first start is dropped
  EXPECT_TRUE(lidar_->TakeRevolutions().empty());
  EXPECT_EQ(lidar_->counters().revolutions, 3u);
  EXPECT_EQ(lidar_->counters().packets, 3u + 400u + 3 * 800u + 1u);  // info, health, rate
  EXPECT_EQ(lidar_->counters().bytes_resynced, 0u);
}

TEST_F(RplidarDriver, RevolutionsAreOnTheGridInTheRobotsConvention) {
  Start();
  const TimePoint before = clock_.Now();
  FeedRevolutions(2, 800);
  const auto revolutions = lidar_->TakeRevolutions();
  ASSERT_EQ(revolutions.size(), 2u);
  const RplidarRevolution& r = revolutions[0];
  // Stamped when complete: the first when the second's start node arrived with its first tenth,
  // 120 ms in; the second when the start node that ends the feed did, 211 ms in.
  EXPECT_EQ(r.stamp, before + milliseconds(120));
  EXPECT_EQ(revolutions[1].stamp, before + milliseconds(211));
  EXPECT_DOUBLE_EQ(r.angle_min_rad, -std::numbers::pi);
  EXPECT_DOUBLE_EQ(r.angle_increment_rad, 0.225 * std::numbers::pi / 180.0);
  ASSERT_EQ(r.ranges_m.size(), 1600u);
  EXPECT_EQ(r.measurements, 800u);
  EXPECT_EQ(r.returns, 800u);
  // Beam 800 points straight ahead: device 180 with the trucks' mounting, the 1 m face.
  EXPECT_NEAR(r.ranges_m[800], 1.0F, 1e-3);
  EXPECT_NEAR(r.ranges_m[800 + 35], 1.0F, 1e-3);  // 7.9 degrees left
  EXPECT_NEAR(r.ranges_m[800 + 50], 2.0F, 1e-3);  // 11.25 degrees left
  EXPECT_NEAR(r.ranges_m[400], 2.0F, 1e-3);
  for (const float range : r.ranges_m) {
    ASSERT_FALSE(std::isnan(range));  // 800 samples fill 1600 beams
  }
}

TEST_F(RplidarDriver, TheMountingYawTurnsTheScan) {
  RplidarConfig config;
  config.grid.mounting_yaw_rad = 0.0;  // the device's 0 forward: the 1 m face is behind
  Make(config);
  Start();
  FeedRevolutions(1, 800);
  const auto revolutions = lidar_->TakeRevolutions();
  ASSERT_EQ(revolutions.size(), 1u);
  EXPECT_NEAR(revolutions[0].ranges_m[0], 1.0F, 1e-3);  // -180 degrees
  EXPECT_NEAR(revolutions[0].ranges_m[800], 2.0F, 1e-3);
}

TEST_F(RplidarDriver, NodesGoingBackwardsAreDroppedAndCounted) {
  Start();
  auto nodes = Revolution(800, 700);
  auto turn = Revolution(800);
  std::swap(turn[100], turn[101]);
  nodes.insert(nodes.end(), turn.begin(), turn.end());
  nodes.push_back(NodeAt(0, 800));
  nodes.push_back(NodeAt(1, 800));
  Feed(NodeBytes(nodes));
  Step(milliseconds(5));
  const auto revolutions = lidar_->TakeRevolutions();
  ASSERT_EQ(revolutions.size(), 1u);
  EXPECT_EQ(revolutions[0].measurements, 799u);
  EXPECT_EQ(lidar_->counters().packets_out_of_order, 1u);
}

TEST_F(RplidarDriver, ABadCheckBitIsSkippedAndCounted) {
  Start();
  Bytes bytes = NodeBytes(Revolution(800, 700));
  Bytes turn = NodeBytes(Revolution(800));
  turn[5 * 300 + 1] &= 0xFE;
  bytes.insert(bytes.end(), turn.begin(), turn.end());
  const Bytes next = NodeBytes({NodeAt(0, 800), NodeAt(1, 800)});
  bytes.insert(bytes.end(), next.begin(), next.end());
  Feed(bytes);
  Step(milliseconds(5));
  const auto revolutions = lidar_->TakeRevolutions();
  ASSERT_EQ(revolutions.size(), 1u);
  EXPECT_EQ(revolutions[0].measurements, 798u);  // the bad node and the one before it
  EXPECT_EQ(lidar_->counters().check_bit_errors, 1u);
  EXPECT_EQ(lidar_->counters().bytes_resynced, 10u);
}

TEST_F(RplidarDriver, AHealthErrorIsAnsweredWithAResetAndARetry) {
  lidar_->Poll();
  (void)Written();
  Step(milliseconds(20));
  ASSERT_EQ(Written(), rplidar::EncodeRequest(Command::kGetInfo));
  Feed(Answer(DataType::kDeviceInfo, ToBytes(rplidar::EncodeDeviceInfo(A3Info()))));
  Step(milliseconds(1));
  ASSERT_EQ(Written(), rplidar::EncodeRequest(Command::kGetHealth));
  Feed(Answer(DataType::kDeviceHealth,
              ToBytes(rplidar::EncodeDeviceHealth({rplidar::HealthStatus::kError, 0x8001}))));
  Step(milliseconds(1));
  EXPECT_EQ(Written(), rplidar::EncodeRequest(Command::kReset));
  EXPECT_EQ(lidar_->state(), RplidarState::kHealthError);
  EXPECT_NE(lidar_->reason().find("0x8001"), std::string::npos) << lidar_->reason();
  // The reboot's banner is not a response.
  const std::string banner = "RP LIDAR System.\r\n";
  Feed(Bytes(banner.begin(), banner.end()));
  Step(milliseconds(500));
  EXPECT_TRUE(Written().empty());
  Step(milliseconds(500));  // reset_settle
  EXPECT_EQ(Written(), rplidar::EncodeRequest(Command::kStop));
  EXPECT_EQ(lidar_->state(), RplidarState::kProbing);
  const RplidarCounters c = lidar_->counters();
  EXPECT_EQ(c.health_errors, 1u);
  EXPECT_EQ(c.resets, 1u);
  EXPECT_EQ(c.restarts, 1u);
  EXPECT_EQ(c.bytes_ignored, banner.size());
}

TEST_F(RplidarDriver, AHealthWarningScansButSaysSo) {
  Start({rplidar::HealthStatus::kWarning, 0x0042});
  FeedRevolutions(1, 400);
  EXPECT_EQ(lidar_->state(), RplidarState::kHealthWarning);
  EXPECT_NE(lidar_->reason().find("0x0042"), std::string::npos);
  EXPECT_EQ(lidar_->TakeRevolutions().size(), 1u);
}

TEST_F(RplidarDriver, AScanThatStopsDeliveringIsRestarted) {
  Start();
  FeedRevolutions(1, 400);
  ASSERT_EQ(lidar_->state(), RplidarState::kScanning);
  (void)Written();
  Step(milliseconds(499));
  EXPECT_EQ(lidar_->state(), RplidarState::kScanning);
  Step(milliseconds(1));
  EXPECT_EQ(lidar_->state(), RplidarState::kStalled);
  EXPECT_EQ(Written(), rplidar::EncodeRequest(Command::kStop));
  EXPECT_NE(lidar_->reason().find("no scan data for 500 ms"), std::string::npos);
  EXPECT_EQ(lidar_->counters().stalls, 1u);
  Step(milliseconds(200));  // retry_initial
  EXPECT_EQ(Written(), rplidar::EncodeRequest(Command::kStop));
  EXPECT_EQ(lidar_->state(), RplidarState::kProbing);
  EXPECT_EQ(lidar_->counters().restarts, 1u);
}

TEST_F(RplidarDriver, NoDataAfterTheScanRequestIsAStalledSpinUp) {
  Start();
  Step(milliseconds(2999));
  EXPECT_EQ(lidar_->state(), RplidarState::kStarting);
  Step(milliseconds(1));
  EXPECT_EQ(lidar_->state(), RplidarState::kStalled);
  EXPECT_NE(lidar_->reason().find("motor"), std::string::npos) << lidar_->reason();
}

TEST_F(RplidarDriver, ASilentDeviceIsRetriedWithADoublingBackoff) {
  lidar_->Poll();
  (void)Written();
  TimePoint info_at = clock_.Now() + milliseconds(20);
  for (const int backoff_ms : {200, 400, 800, 1600}) {
    while (clock_.Now() < info_at) {
      Step(milliseconds(1));
    }
    ASSERT_EQ(Written(), rplidar::EncodeRequest(Command::kGetInfo));
    Step(milliseconds(500));  // response_timeout
    EXPECT_EQ(lidar_->state(), RplidarState::kProbing);
    EXPECT_NE(lidar_->reason().find("no answer to GET_INFO"), std::string::npos);
    Step(milliseconds(backoff_ms - 1));
    EXPECT_TRUE(Written().empty()) << backoff_ms;
    Step(milliseconds(1));
    EXPECT_EQ(Written(), rplidar::EncodeRequest(Command::kStop)) << backoff_ms;
    info_at = clock_.Now() + milliseconds(20);
  }
  EXPECT_EQ(lidar_->counters().request_timeouts, 4u);
}

TEST_F(RplidarDriver, AReadErrorDisconnectsAndTheDriverProbesWhenTheStreamWorksAgain) {
  Start();
  FeedRevolutions(1, 400);
  (void)lidar_->TakeRevolutions();
  Feed(NodeBytes(Revolution(400, 0)));  // a revolution in progress, lost with the device
  stream_.read_error = Status(StatusCode::kUnavailable, "/dev/ttyUSB0: disconnected (hung up)");
  Step(milliseconds(1));
  EXPECT_EQ(lidar_->state(), RplidarState::kDisconnected);
  EXPECT_NE(lidar_->reason().find("hung up"), std::string::npos);
  Step(milliseconds(100));
  EXPECT_EQ(lidar_->counters().disconnects, 1u);
  EXPECT_TRUE(Written().empty());
  stream_.read_error = Status::Ok();
  Step(milliseconds(1));
  EXPECT_EQ(lidar_->state(), RplidarState::kProbing);
  EXPECT_EQ(Written(), rplidar::EncodeRequest(Command::kStop));
  EXPECT_EQ(lidar_->counters().restarts, 1u);
  EXPECT_TRUE(lidar_->TakeRevolutions().empty());
}

TEST_F(RplidarDriver, AWriteErrorDisconnects) {
  stream_.write_error = Status(StatusCode::kUnavailable, "gone");
  lidar_->Poll();
  EXPECT_EQ(lidar_->state(), RplidarState::kDisconnected);
  EXPECT_EQ(lidar_->counters().disconnects, 1u);
}

TEST_F(RplidarDriver, UnclaimedRevolutionsAreCappedOldestFirst) {
  RplidarConfig config;
  config.max_pending_revolutions = 2;
  Make(config);
  Start();
  FeedRevolutions(5, 200);
  const auto revolutions = lidar_->TakeRevolutions();
  ASSERT_EQ(revolutions.size(), 2u);
  EXPECT_LT(revolutions[0].stamp, revolutions[1].stamp);
  EXPECT_EQ(lidar_->counters().revolutions_dropped, 3u);
}

TEST_F(RplidarDriver, ShutdownStopsTheScanAndTheMotor) {
  Start();
  (void)Written();
  lidar_->Shutdown();
  Bytes expected = rplidar::EncodeRequest(Command::kStop);
  const Bytes motor = rplidar::EncodeSetMotorPwmRequest(0);
  expected.insert(expected.end(), motor.begin(), motor.end());
  EXPECT_EQ(Written(), expected);
}

TEST(RplidarConfigValidation, RefusesNonsense) {
  RplidarConfig config;
  EXPECT_TRUE(Validate(config).ok());
  config.retry_initial = milliseconds(10000);
  EXPECT_FALSE(Validate(config).ok());
  config = {};
  config.grid.angle_increment_rad = -1.0;
  EXPECT_NE(Validate(config).message().find("angle_increment_rad"), std::string::npos);
  config = {};
  config.motor_pwm = 2000;
  EXPECT_FALSE(Validate(config).ok());
  MemoryStream stream;
  ManualClock clock;
  EXPECT_FALSE(Rplidar::Create(stream, clock, config).ok());
}

}  // namespace
}  // namespace cyclops::drivers

#include "emulated_rplidar.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "cyclops/common/clock.hpp"
#include "hash_noise.hpp"

namespace cyclops::drivers::rplidar::emulator {
namespace {

constexpr std::uint32_t kFullTurnQ6 = 360 * 64;
// Separate hash streams, so that no two kinds of draw share numbers.
constexpr std::uint64_t kPhaseStream = 1;
constexpr std::uint64_t kNoiseStream = 2;
constexpr std::uint64_t kTruncateStream = 3;
constexpr std::uint64_t kGarbageStream = 4;
constexpr std::uint64_t kGarbageBytesStream = 5;

double WrapDeg(double angle_deg) {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0.0) {
    a += 360.0;
  }
  return a >= 360.0 ? 0.0 : a;
}

// The legacy format's per-sample angle compensation: on the real device it follows from the
// optics' geometry and the distance. Here a smooth function of the distance of the same size
// (about a degree at a metre), so that the field and its sign are exercised.
double CompensationDeg(double range_m) {
  return range_m > 0.0 ? std::atan2(0.02, range_m) * 180.0 / std::numbers::pi : 0.0;
}

// What a reboot prints before the core answers again: text, not a response.
constexpr std::string_view kBanner =
    "RP LIDAR System.\r\nFirmware Ver 1.29 - cyclops emulator\r\nHardware Rev 6\r\n";

}  // namespace

rplidar::DeviceInfo EmulatorConfig::DefaultInfo() {
  rplidar::DeviceInfo info;
  info.model = 0x31;
  info.firmware_major = 1;
  info.firmware_minor = 29;
  info.hardware = 6;
  constexpr std::string_view kSerial = "CYCLOPS-EMU-A3\0\0";
  std::copy(kSerial.begin(), kSerial.begin() + 16, info.serial.begin());
  return info;
}

EmulatedRplidar::EmulatedRplidar(const EmulatorConfig& config, const ScanSource& source)
    : config_(config), source_(source), health_(config.health) {}

EmulatorCounters EmulatedRplidar::counters() const {
  EmulatorCounters c = counters_;
  c.requests = requests_.counters().requests;
  c.request_checksum_errors = requests_.counters().checksum_errors;
  c.bytes_skipped = requests_.counters().bytes_skipped;
  return c;
}

void EmulatedRplidar::Receive(std::span<const std::uint8_t> bytes, TimePoint now) {
  pending_.clear();
  requests_.Feed(bytes, pending_);
  for (const rplidar::Request& request : pending_) {
    Handle(request, now);
  }
}

std::vector<std::uint8_t> EmulatedRplidar::TakeOutput() {
  std::vector<std::uint8_t> out;
  out.swap(out_);
  return out;
}

void EmulatedRplidar::PowerCycle() {
  StopScan();
  motor_pwm_ = 0;
  motor_on_since_.reset();
  health_ = config_.health;
  requests_ = rplidar::RequestDecoder{};
  out_.clear();
}

void EmulatedRplidar::Handle(const rplidar::Request& request, TimePoint now) {
  using rplidar::Command;
  using rplidar::DataType;
  switch (request.command) {
    case Command::kStop:
      StopScan();
      return;
    case Command::kReset:
      // A reboot: the scan and the motor stop, a protection stop is cleared.
      StopScan();
      motor_pwm_ = 0;
      motor_on_since_.reset();
      if (health_ == rplidar::HealthStatus::kError) {
        health_ = rplidar::HealthStatus::kGood;
      }
      ++counters_.resets;
      Send(std::vector<std::uint8_t>(kBanner.begin(), kBanner.end()));
      return;
    case Command::kScan:
    case Command::kForceScan:
      StartScan(ScanFormat::kStandard, now);
      return;
    case Command::kExpressScan:
      if (request.payload.size() != 5) {
        ++counters_.requests_ignored;
        return;
      }
      // Working mode 0 is the legacy format; this emulator answers any other with dense capsules.
      StartScan(request.payload[0] == 0 ? ScanFormat::kLegacy : ScanFormat::kDense, now);
      return;
    case Command::kGetInfo:
      StopScan();
      Answer(DataType::kDeviceInfo, rplidar::EncodeDeviceInfo(config_.info));
      return;
    case Command::kGetHealth: {
      StopScan();
      const rplidar::DeviceHealth health{health_, health_ == rplidar::HealthStatus::kGood
                                                      ? std::uint16_t{0}
                                                      : config_.health_error_code};
      Answer(DataType::kDeviceHealth, rplidar::EncodeDeviceHealth(health));
      return;
    }
    case Command::kGetSampleRate: {
      StopScan();
      const auto us = static_cast<std::uint16_t>(
          std::clamp(std::lround(1e6 / config_.sample_rate_hz), 1L, 65535L));
      Answer(DataType::kSampleRate, rplidar::EncodeSampleRate({us, us}));
      return;
    }
    case Command::kSetMotorPwm: {
      if (request.payload.size() != 2) {
        ++counters_.requests_ignored;
        return;
      }
      const auto pwm = static_cast<std::uint16_t>(
          std::min(request.payload[0] | (request.payload[1] << 8U), 1023));
      if (pwm > 0 && motor_pwm_ == 0) {
        motor_on_since_ = now;
        next_packet_ = 0;  // a scan waiting for the motor starts when it has spun up
      } else if (pwm == 0) {
        motor_on_since_.reset();
      }
      motor_pwm_ = pwm;
      return;
    }
  }
  ++counters_.requests_ignored;
}

void EmulatedRplidar::Answer(rplidar::DataType type, std::span<const std::uint8_t> payload) {
  const auto descriptor = rplidar::EncodeDescriptor(rplidar::DescriptorFor(type));
  std::vector<std::uint8_t> bytes(descriptor.begin(), descriptor.end());
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  Send(std::move(bytes));
}

void EmulatedRplidar::StartScan(ScanFormat format, TimePoint now) {
  if (health_ == rplidar::HealthStatus::kError) {
    ++counters_.requests_ignored;  // protection stop: only a reset helps
    return;
  }
  StopScan();
  const rplidar::DataType type = format == ScanFormat::kStandard ? rplidar::DataType::kScanNode
                                 : format == ScanFormat::kLegacy ? rplidar::DataType::kLegacyCapsule
                                                                 : rplidar::DataType::kDenseCapsule;
  const auto descriptor = rplidar::EncodeDescriptor(rplidar::DescriptorFor(type));
  Send(std::vector<std::uint8_t>(descriptor.begin(), descriptor.end()));
  scan_ = format;
  scan_requested_ = now;
  ++session_;
  phase_deg_ = 360.0 * Unit(Hash(config_.seed, kPhaseStream, session_));
  next_packet_ = 0;
  ++counters_.scans_started;
}

void EmulatedRplidar::StopScan() {
  scan_.reset();
  held_.reset();
}

std::size_t EmulatedRplidar::SamplesPerPacket() const {
  switch (scan_.value_or(ScanFormat::kStandard)) {
    case ScanFormat::kStandard:
      return 1;
    case ScanFormat::kLegacy:
      return rplidar::kLegacySamples;
    case ScanFormat::kDense:
      return rplidar::kDenseSamples;
  }
  return 1;
}

void EmulatedRplidar::Advance(TimePoint now) {
  if (!scan_ || !motor_on_since_) {
    return;
  }
  const TimePoint t0 = std::max(
      scan_requested_, *motor_on_since_ + std::chrono::duration_cast<Duration>(config_.spinup));
  if (now < t0) {
    return;
  }
  const double elapsed_s = ToSeconds(now - t0);
  const auto per = static_cast<std::uint64_t>(SamplesPerPacket());
  // Sample n is measured at n / rate; a packet goes out once its last sample is measured.
  const auto measured =
      static_cast<std::uint64_t>(std::floor(elapsed_s * config_.sample_rate_hz)) + 1;
  const std::uint64_t due = measured / per;
  // A device sends in real time and never a backlog: what the emulator fell more than a
  // second behind on is lost, as it would be.
  const auto backlog =
      static_cast<std::uint64_t>(std::ceil(config_.sample_rate_hz / static_cast<double>(per)));
  if (due > next_packet_ + backlog) {
    counters_.samples_skipped += (due - backlog - next_packet_) * per;
    next_packet_ = due - backlog;
  }
  while (next_packet_ < due) {
    EmitPacket(next_packet_++);
  }
}

double EmulatedRplidar::NominalDeg(std::uint64_t n) const {
  return phase_deg_ + static_cast<double>(n) * 360.0 * config_.rotation_hz / config_.sample_rate_hz;
}

EmulatedRplidar::Angle EmulatedRplidar::AngleOf(std::uint64_t n) const {
  const double nominal = NominalDeg(n);
  auto revolution = static_cast<std::uint64_t>(std::floor(nominal / 360.0));
  auto q6 = static_cast<std::uint32_t>(std::lround(WrapDeg(nominal) * 64.0));
  if (q6 >= kFullTurnQ6) {  // rounded up to a full turn
    q6 -= kFullTurnQ6;
    ++revolution;
  }
  return {static_cast<std::uint16_t>(q6), revolution};
}

EmulatedRplidar::Measured EmulatedRplidar::Measure(std::uint64_t revolution, double angle_deg,
                                                   std::uint64_t noise_index) const {
  const Return r = source_.At(revolution, WrapDeg(angle_deg));
  if (r.quality == 0 || !(r.range_m > 0.0)) {
    return {0.0, 0};
  }
  const double noisy_m =
      r.range_m +
      config_.range_noise_m * Gaussian(config_.seed, kNoiseStream + (session_ << 8U), noise_index);
  if (!(noisy_m > 0.0)) {
    return {0.0, 0};
  }
  return {noisy_m * 1000.0, std::min<std::uint8_t>(r.quality, 63)};
}

std::vector<std::uint8_t> EmulatedRplidar::EncodeNode(std::uint64_t n) const {
  const Angle angle = AngleOf(n);
  rplidar::ScanNode node;
  node.start = n > 0 && AngleOf(n - 1).revolution != angle.revolution;
  node.angle_q6 = angle.q6;
  const Measured m = Measure(angle.revolution, angle.q6 / 64.0, n);
  const double q2 = std::round(m.distance_mm * 4.0);
  if (q2 > 0.0 && q2 <= 65535.0) {  // beyond the field's 16.4 m: no return
    node.distance_q2 = static_cast<std::uint16_t>(q2);
    node.quality = m.quality;
  }
  const auto bytes = rplidar::EncodeScanNode(node);
  return {bytes.begin(), bytes.end()};
}

std::vector<std::uint8_t> EmulatedRplidar::EncodeLegacy(std::uint64_t packet) const {
  const std::uint64_t n0 = packet * rplidar::kLegacySamples;
  const Angle start = AngleOf(n0);
  const Angle next = AngleOf(n0 + rplidar::kLegacySamples);
  const double diff_deg = rplidar::CapsuleAngleDiffDeg(start.q6, next.q6);
  rplidar::LegacyCapsule capsule;
  capsule.start = packet == 0;
  capsule.start_angle_q6 = start.q6;
  for (std::size_t k = 0; k < rplidar::kLegacySamples; ++k) {
    // The angle as the host will compute it, and the revolution it falls in.
    const double nominal_deg =
        start.q6 / 64.0 + diff_deg * static_cast<double>(k) / rplidar::kLegacySamples;
    const std::uint64_t revolution = start.revolution + (nominal_deg >= 360.0 ? 1 : 0);
    const Return probe = source_.At(revolution, WrapDeg(nominal_deg));
    const auto dtheta_q3 = static_cast<std::int8_t>(std::clamp<long>(
        std::lround(CompensationDeg(probe.quality > 0 ? probe.range_m : 0.0) * 8.0), -32, 31));
    const Measured m = Measure(revolution, nominal_deg - dtheta_q3 / 8.0, n0 + k);
    const double mm = std::round(m.distance_mm);
    const auto distance_mm = static_cast<std::uint16_t>(mm > 0.0 && mm < 16384.0 ? mm : 0.0);
    rplidar::ExpressCabin& cabin = capsule.cabins[k / 2];
    if (k % 2 == 0) {
      cabin.distance1_mm = distance_mm;
      cabin.dtheta1_q3 = dtheta_q3;
    } else {
      cabin.distance2_mm = distance_mm;
      cabin.dtheta2_q3 = dtheta_q3;
    }
  }
  const auto bytes = rplidar::EncodeLegacyCapsule(capsule);
  return {bytes.begin(), bytes.end()};
}

std::vector<std::uint8_t> EmulatedRplidar::EncodeDense(std::uint64_t packet) const {
  const std::uint64_t n0 = packet * rplidar::kDenseSamples;
  const Angle start = AngleOf(n0);
  const Angle next = AngleOf(n0 + rplidar::kDenseSamples);
  const double diff_deg = rplidar::CapsuleAngleDiffDeg(start.q6, next.q6);
  rplidar::DenseCapsule capsule;
  capsule.start = packet == 0;
  capsule.start_angle_q6 = start.q6;
  for (std::size_t k = 0; k < rplidar::kDenseSamples; ++k) {
    const double angle_deg =
        start.q6 / 64.0 + diff_deg * static_cast<double>(k) / rplidar::kDenseSamples;
    const std::uint64_t revolution = start.revolution + (angle_deg >= 360.0 ? 1 : 0);
    const double mm = std::round(Measure(revolution, angle_deg, n0 + k).distance_mm);
    capsule.distances_mm[k] = static_cast<std::uint16_t>(mm > 0.0 && mm < 65536.0 ? mm : 0.0);
  }
  const auto bytes = rplidar::EncodeDenseCapsule(capsule);
  return {bytes.begin(), bytes.end()};
}

void EmulatedRplidar::EmitPacket(std::uint64_t packet) {
  std::vector<std::uint8_t> bytes = *scan_ == ScanFormat::kStandard ? EncodeNode(packet)
                                    : *scan_ == ScanFormat::kLegacy ? EncodeLegacy(packet)
                                                                    : EncodeDense(packet);
  ++counters_.packets;
  const std::uint64_t k = ++data_packets_;
  const Faults& f = config_.faults;
  auto due = [k](std::uint32_t every) { return every > 0 && k % every == 0; };
  if (due(f.corrupt_every)) {
    if (*scan_ == ScanFormat::kStandard) {
      bytes[1] = static_cast<std::uint8_t>(bytes[1] & 0xFEU);  // the check bit
    } else {
      bytes[0] = static_cast<std::uint8_t>(bytes[0] ^ 0x01U);  // a checksum bit
    }
    ++counters_.corrupted;
  }
  if (due(f.truncate_every)) {
    bytes.resize(1 + Hash(config_.seed, kTruncateStream, k) % (bytes.size() - 1));
    ++counters_.truncated;
  }
  if (due(f.reorder_every) && !held_) {
    held_ = std::move(bytes);
    ++counters_.reordered;
  } else {
    Send(std::move(bytes));
    if (held_) {
      Send(std::move(*held_));
      held_.reset();
    }
  }
  if (due(f.garbage_every)) {
    const std::uint64_t count = 1 + Hash(config_.seed, kGarbageStream, k) % 16;
    std::vector<std::uint8_t> garbage;
    for (std::uint64_t i = 0; i < count; ++i) {
      garbage.push_back(
          static_cast<std::uint8_t>(Hash(config_.seed, kGarbageBytesStream, k * 16 + i) & 0xFFU));
    }
    Send(std::move(garbage));
    ++counters_.garbage_bursts;
  }
}

void EmulatedRplidar::Send(std::vector<std::uint8_t> bytes) {
  out_.insert(out_.end(), bytes.begin(), bytes.end());
}

}  // namespace cyclops::drivers::rplidar::emulator

#pragma once

// The firmware core on the cheapest possible fake hardware, so that what a benchmark measures
// is the core's own work: a channel that reads from a prepared frame and discards writes, a
// clock the benchmark sets, an encoder that turns at a steady 1 m/s.

#include <cstring>
#include <vector>

#include "cyclops/fw/firmware.hpp"
#include "cyclops/link/endpoint.hpp"

namespace cyclops::bench {

class SpanChannel final : public fw::hal::ByteChannel {
 public:
  std::size_t Read(std::span<std::uint8_t> buffer) override {
    const std::size_t n = std::min(buffer.size(), pending.size());
    std::memcpy(buffer.data(), pending.data(), n);
    pending = pending.subspan(n);
    return n;
  }
  std::size_t WritableBytes() const override { return 1 << 16; }
  void Write(std::span<const std::uint8_t>) override {}

  std::span<const std::uint8_t> pending;
};

struct SetClock final : fw::hal::Clock {
  std::uint64_t NowUs() const override { return now_us; }
  std::uint64_t now_us = 1'000'000;
};
struct NullPulse final : fw::hal::PulseOutput {
  void SetPulseUs(std::uint16_t) override {}
};
// 1 m/s on the default wheel: an edge every 4.45 ms.
struct TurningEncoder final : fw::hal::WheelEncoder {
  fw::hal::EncoderReading Read() const override {
    const std::uint64_t edge_us = 4450;
    return {static_cast<std::int32_t>(clock->now_us / edge_us), clock->now_us / edge_us * edge_us};
  }
  const SetClock* clock = nullptr;
};
struct NullWatchdog final : fw::hal::Watchdog {
  void Kick() override {}
};
struct ErasedParamStore final : fw::hal::ParamStore {
  bool Read(std::span<std::uint8_t> out) override {
    std::memset(out.data(), 0xFF, out.size());
    return true;
  }
  bool Write(std::span<const std::uint8_t>) override { return true; }
};

// An armed firmware, fed one fresh DriveCommand frame per call.
class FirmwareOnSpans {
 public:
  static constexpr std::size_t kFrames = 4096;

  explicit FirmwareOnSpans(const fw::Params& params = fw::Params::ForTruck(0))
      : encoder_(MakeEncoder(clock_)),
        firmware_(fw::hal::Board{clock_, channel_, esc_, servo_, encoder_, watchdog_, store_,
                                 cyclops_link_ResetCause_RESET_CAUSE_POWER_ON},
                  params, "bench") {
    link::Endpoint host;
    Feed(host.Encode(link::HostHello(1)));
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
      c.sequence = i + 1;
      c.speed_ref_mps = 1.2f;
      c.steering_rad = -0.0873f;
      c.arm = i == 0;
      // A whole stop path, as the truck stack sends with every command.
      c.stop_path_step_m = 0.2f;
      c.stop_path_rad_count = 8;
      for (pb_size_t k = 0; k < c.stop_path_rad_count; ++k) {
        c.stop_path_rad[k] = -0.0873f + 0.01f * static_cast<float>(k);
      }
      const auto frame = host.Encode(c);
      frames_.emplace_back(frame.begin(), frame.end());
    }
    FeedNextCommand();  // arms
  }

  void FeedNextCommand() {
    if (next_ == frames_.size()) {
      // Sequences must keep rising: start a new host session and go round again.
      RestartSession();
    }
    Feed(frames_[next_++]);
  }

  // One millisecond of a driving truck: a DriveCommand every 20 ms (the Jetson's rate), and
  // whatever falls due (control tick, telemetry, heartbeat). As the boards' main loops do, the
  // core is polled only when bytes arrived or its next deadline passed.
  void RunOneMillisecond() {
    clock_.now_us += 1000;
    if (clock_.now_us % 20'000 == 0) {
      FeedNextCommand();
    } else if (clock_.now_us >= firmware_.next_deadline_us()) {
      firmware_.Poll();
    }
  }

  const fw::Firmware& firmware() const { return firmware_; }

 private:
  static TurningEncoder MakeEncoder(const SetClock& clock) {
    TurningEncoder encoder;
    encoder.clock = &clock;
    return encoder;
  }

  void Feed(std::span<const std::uint8_t> bytes) {
    channel_.pending = bytes;
    firmware_.Poll();
  }

  void RestartSession() {
    link::Endpoint host;
    Feed(host.Encode(link::HostHello(++sessions_)));
    next_ = 0;
  }

  SetClock clock_;
  SpanChannel channel_;
  NullPulse esc_;
  NullPulse servo_;
  TurningEncoder encoder_;
  NullWatchdog watchdog_;
  ErasedParamStore store_;
  fw::Firmware firmware_;
  std::vector<std::vector<std::uint8_t>> frames_;
  std::size_t next_ = 0;
  std::uint32_t sessions_ = 1;
};

}  // namespace cyclops::bench

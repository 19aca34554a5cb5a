#pragma once

// Fakes of every hal interface, for host tests and fuzz harnesses of the firmware core.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "cyclops/fw/hal/board.hpp"
#include "cyclops/fw/ram_param_store.hpp"

namespace cyclops::fw::testing {

class FakeClock final : public hal::Clock {
 public:
  std::uint64_t NowUs() const override { return now_us; }
  std::uint64_t now_us = 1'000'000;
};

class FakeChannel final : public hal::ByteChannel {
 public:
  std::size_t Read(std::span<std::uint8_t> buffer) override {
    std::size_t n = 0;
    while (n < buffer.size() && !rx.empty()) {
      buffer[n++] = rx.front();
      rx.pop_front();
    }
    return n;
  }
  std::size_t WritableBytes() const override {
    return tx.size() >= tx_capacity ? 0 : tx_capacity - tx.size();
  }
  void Write(std::span<const std::uint8_t> bytes) override {
    tx.insert(tx.end(), bytes.begin(), bytes.end());
  }
  void Inject(std::span<const std::uint8_t> bytes) {
    rx.insert(rx.end(), bytes.begin(), bytes.end());
  }

  std::deque<std::uint8_t> rx;
  std::vector<std::uint8_t> tx;
  std::size_t tx_capacity = 1 << 20;
};

class FakePulse final : public hal::PulseOutput {
 public:
  void SetPulseUs(std::uint16_t pulse) override {
    pulse_us = pulse;
    ++writes;
  }
  std::uint16_t pulse_us = 0;
  std::uint32_t writes = 0;
};

class FakeEncoder final : public hal::WheelEncoder {
 public:
  hal::EncoderReading Read() const override { return reading; }
  hal::EncoderReading reading;
};

class FakeWatchdog final : public hal::Watchdog {
 public:
  void Kick() override { ++kicks; }
  std::uint32_t kicks = 0;
};

// The RAM store (erased at first, keeps what was written) that counts the core's writes and
// can be told to fail them. A test sets the stored bytes through `ram` directly.
class FakeParamStore final : public hal::ParamStore {
 public:
  bool Read(std::span<std::uint8_t> out) override { return ram.Read(out); }
  bool Write(std::span<const std::uint8_t> image) override {
    ++writes;
    return !fail_writes && ram.Write(image);
  }
  RamParamStore ram;
  bool fail_writes = false;
  std::uint32_t writes = 0;
};

struct FakeBoard {
  FakeClock clock;
  FakeChannel link;
  FakePulse esc;
  FakePulse servo;
  FakeEncoder encoder;
  FakeWatchdog watchdog;
  FakeParamStore param_store;

  hal::Board board() {
    return {clock,   link,     esc,         servo,
            encoder, watchdog, param_store, cyclops_link_ResetCause_RESET_CAUSE_POWER_ON};
  }
};

}  // namespace cyclops::fw::testing

#pragma once

#include <cstdint>

#include "cyclops/fw/hal/pulse_output.hpp"
#include "cyclops/fw/hal/wheel_encoder.hpp"

namespace cyclops::fw::sim {

// A stand-in for the truck on the bench: the ESC pulse sets a steady speed through the truck's
// motor map f(p) (zero in the dead band), reached with a first-order lag; the wheel turns the
// encoder, whose edges carry the exact time they would happen. The simulator replaces this
// with its full vehicle model.
class Plant final : public hal::WheelEncoder {
 public:
  struct Config {
    float motor_a_mps_per_us2;
    float motor_b_mps_per_us;
    float motor_c_mps;
    float esc_neutral_us;
    float lag_s;
    float counts_per_rev;
    float wheel_diameter_m;
  };

  explicit Plant(const Config& config);

  // Integrates from the previous call to `now_us`.
  void Advance(std::uint64_t now_us);
  hal::EncoderReading Read() const override { return reading_; }

  hal::PulseOutput& esc() { return esc_; }
  hal::PulseOutput& servo() { return servo_; }
  float speed_mps() const { return speed_mps_; }
  std::uint16_t esc_pulse_us() const { return esc_.pulse_us; }
  std::uint16_t servo_pulse_us() const { return servo_.pulse_us; }

 private:
  struct Pulse final : hal::PulseOutput {
    void SetPulseUs(std::uint16_t p) override { pulse_us = p; }
    std::uint16_t pulse_us = 1500;
  };

  float SteadySpeedMps(float pulse_us) const;

  Config config_;
  Pulse esc_;
  Pulse servo_;
  float metres_per_count_;
  std::uint64_t now_us_ = 0;
  float speed_mps_ = 0.0f;
  double distance_m_ = 0.0;
  hal::EncoderReading reading_{};
};

}  // namespace cyclops::fw::sim

#pragma once

#include <cstdint>

#include "cyclops/fw/hal/pulse_output.hpp"
#include "cyclops/fw/hal/wheel_encoder.hpp"

namespace cyclops::fw::sim {

// The truck's actuators and wheel encoder as the firmware sees them, for the simulator, the
// host build and the QEMU images:
//  - ESC -> speed: the pulse sets a steady speed through the truck's motor map f(p) (paper
//    Table II), zero in the dead band (at or below neutral, or where f(p) <= 0); the speed follows
//    with a first-order lag, a faster one while driven (the motor) than while coasting (only
//    rolling drag slows the truck: the ESCs cannot brake).
//  - servo -> steering angle: the pulse maps to an angle through the servo's own centre and
//    scale (which the firmware's parameters may miscalibrate), followed with a lag and a rate
//    limit, within the mechanical limit.
//  - encoder: on the front wheel, which in a turn rolls 1/cos(steering) times the rear axle's
//    distance; every edge carries the time it would happen.
class Plant final : public hal::WheelEncoder {
 public:
  struct Config {
    float motor_a_mps_per_us2;
    float motor_b_mps_per_us;
    float motor_c_mps;
    float esc_neutral_us;
    float drive_lag_s;
    float coast_lag_s;
    float counts_per_rev;
    float wheel_diameter_m;
    float servo_center_us;
    float servo_us_per_rad;
    float servo_lag_s;
    float servo_rate_rad_per_s;
    float steering_limit_rad;
  };

  // The original trucks' servo (1480 us, 12 us/deg) and estimates for the drive train.
  static Config Defaults(float motor_a_mps_per_us2, float motor_b_mps_per_us, float motor_c_mps);

  explicit Plant(const Config& config);

  // Integrates from the previous call to `now_us`.
  void Advance(std::uint64_t now_us);
  hal::EncoderReading Read() const override { return reading_; }

  hal::PulseOutput& esc() { return esc_; }
  hal::PulseOutput& servo() { return servo_; }
  // At the rear axle (the vehicle model's reference point).
  float speed_mps() const { return speed_mps_; }
  float steering_rad() const { return steering_rad_; }
  std::uint16_t esc_pulse_us() const { return esc_.pulse_us; }
  std::uint16_t servo_pulse_us() const { return servo_.pulse_us; }
  // f(p) for the current ESC pulse: the speed the truck settles at.
  float SteadySpeedMps() const { return SteadySpeedMps(static_cast<float>(esc_.pulse_us)); }
  float SteadySpeedMps(float pulse_us) const;

 private:
  struct Pulse final : hal::PulseOutput {
    explicit Pulse(std::uint16_t initial) : pulse_us(initial) {}
    void SetPulseUs(std::uint16_t p) override { pulse_us = p; }
    std::uint16_t pulse_us;
  };

  void AdvanceSteering(double dt_s);

  Config config_;
  Pulse esc_;
  Pulse servo_;
  double metres_per_count_;
  std::uint64_t now_us_ = 0;
  float speed_mps_ = 0.0f;
  float steering_rad_ = 0.0f;
  double wheel_distance_m_ = 0.0;
  hal::EncoderReading reading_{};
};

}  // namespace cyclops::fw::sim

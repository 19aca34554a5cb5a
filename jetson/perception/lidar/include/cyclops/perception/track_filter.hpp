#pragma once

// A constant-velocity Kalman filter on one coordinate: state [position, rate], white
// acceleration of spectral density accel_sigma^2 as process noise. The tracker runs one per
// axis (gap, lateral): the two are measured independently, so the 4-state filter would be
// block diagonal anyway.

#include <Eigen/Core>

namespace cyclops::perception {

class ConstantVelocityFilter {
 public:
  void Reset(double position, double position_variance, double rate_variance);
  void Predict(double dt_s, double accel_sigma_mps2);
  void Correct(double measured_position, double measurement_variance);
  // Moves the position to a measurement outright, keeping the rate: for a track whose
  // measurement jumped (another face of the same body) rather than its body.
  void Restart(double position, double position_variance);

  double position() const { return x_(0); }
  double rate() const { return x_(1); }
  double position_variance() const { return p_(0, 0); }
  double rate_variance() const { return p_(1, 1); }

 private:
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Identity();
};

}  // namespace cyclops::perception

#include "cyclops/perception/track_filter.hpp"

namespace cyclops::perception {

void ConstantVelocityFilter::Reset(double position, double position_variance,
                                   double rate_variance) {
  x_ << position, 0.0;
  p_ << position_variance, 0.0, 0.0, rate_variance;
}

void ConstantVelocityFilter::Restart(double position, double position_variance) {
  x_(0) = position;
  p_(0, 0) = position_variance;
  p_(0, 1) = p_(1, 0) = 0.0;
}

void ConstantVelocityFilter::Predict(double dt_s, double accel_sigma_mps2) {
  if (!(dt_s > 0.0)) {
    return;
  }
  Eigen::Matrix2d a;
  a << 1.0, dt_s, 0.0, 1.0;
  // Discretised white acceleration: q [dt^3/3, dt^2/2; dt^2/2, dt].
  const double q = accel_sigma_mps2 * accel_sigma_mps2;
  const double dt2 = dt_s * dt_s;
  Eigen::Matrix2d process;
  process << q * dt2 * dt_s / 3.0, q * dt2 / 2.0, q * dt2 / 2.0, q * dt_s;
  x_ = a * x_;
  p_ = a * p_ * a.transpose() + process;
}

void ConstantVelocityFilter::Correct(double measured_position, double measurement_variance) {
  // H = [1 0]: the gain is the first column of P over the innovation variance.
  const double innovation = measured_position - x_(0);
  const double s = p_(0, 0) + measurement_variance;
  const Eigen::Vector2d k = p_.col(0) / s;
  x_ += k * innovation;
  // Joseph form keeps P symmetric and positive under rounding.
  Eigen::Matrix2d i_kh = Eigen::Matrix2d::Identity();
  i_kh(0, 0) -= k(0);
  i_kh(1, 0) -= k(1);
  p_ = i_kh * p_ * i_kh.transpose() + measurement_variance * k * k.transpose();
}

}  // namespace cyclops::perception

#include "cyclops/sim/tractor_trailer.hpp"

#include <cmath>

namespace cyclops::sim {

std::array<Vec2, 4> Box2::Corners() const {
  const Vec2 f = 0.5 * length_m * UnitVector(heading_rad);
  const Vec2 l = 0.5 * width_m * LeftNormal(heading_rad);
  return {centre + f + l, centre - f + l, centre - f - l, centre + f - l};
}

bool Box2::Contains(Vec2 p) const {
  const Vec2 d = p - centre;
  return std::fabs(d.Dot(UnitVector(heading_rad))) <= 0.5 * length_m &&
         std::fabs(d.Dot(LeftNormal(heading_rad))) <= 0.5 * width_m;
}

std::array<double, 4> TractorTrailer::Derivative(const TractorTrailerState& s, double v,
                                                 double steering_rad) const {
  const double tan_d = std::tan(steering_rad);
  const double phi = s.tractor_heading_rad - s.trailer_heading_rad;
  const double l0 = geometry_.wheelbase_m;
  const double l1 = geometry_.trailer_length_m;
  const double m = geometry_.hitch_offset_m;
  return {v * std::cos(s.tractor_heading_rad), v * std::sin(s.tractor_heading_rad), v / l0 * tan_d,
          v / l1 * (std::sin(phi) - m / l0 * tan_d * std::cos(phi))};
}

TractorTrailerState TractorTrailer::Step(const TractorTrailerState& s, double v,
                                         double steering_rad, double dt_s) const {
  auto add = [](const TractorTrailerState& base, const std::array<double, 4>& d, double h) {
    return TractorTrailerState{{base.rear_axle.x_m + h * d[0], base.rear_axle.y_m + h * d[1]},
                               base.tractor_heading_rad + h * d[2],
                               base.trailer_heading_rad + h * d[3]};
  };
  const auto k1 = Derivative(s, v, steering_rad);
  const auto k2 = Derivative(add(s, k1, 0.5 * dt_s), v, steering_rad);
  const auto k3 = Derivative(add(s, k2, 0.5 * dt_s), v, steering_rad);
  const auto k4 = Derivative(add(s, k3, dt_s), v, steering_rad);
  std::array<double, 4> d{};
  for (std::size_t i = 0; i < d.size(); ++i) {
    d[i] = (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
  }
  TractorTrailerState next = add(s, d, dt_s);
  next.tractor_heading_rad = WrapAngle(next.tractor_heading_rad);
  next.trailer_heading_rad = WrapAngle(next.trailer_heading_rad);
  return next;
}

Vec2 TractorTrailer::Hitch(const TractorTrailerState& s) const {
  return s.rear_axle - geometry_.hitch_offset_m * UnitVector(s.tractor_heading_rad);
}

Vec2 TractorTrailer::TrailerAxle(const TractorTrailerState& s) const {
  return Hitch(s) - geometry_.trailer_length_m * UnitVector(s.trailer_heading_rad);
}

Vec2 TractorTrailer::FrontAxle(const TractorTrailerState& s) const {
  return s.rear_axle + geometry_.wheelbase_m * UnitVector(s.tractor_heading_rad);
}

Vec2 TractorTrailer::TrailerRearFaceCentre(const TractorTrailerState& s) const {
  return TrailerAxle(s) - geometry_.trailer_rear_m * UnitVector(s.trailer_heading_rad);
}

Vec2 TractorTrailer::TractorFront(const TractorTrailerState& s) const {
  return FrontAxle(s) + geometry_.tractor_front_m * UnitVector(s.tractor_heading_rad);
}

Box2 TractorTrailer::TractorBox(const TractorTrailerState& s) const {
  const double front = geometry_.wheelbase_m + geometry_.tractor_front_m;
  const double rear = geometry_.tractor_rear_m;
  const Vec2 centre = s.rear_axle + 0.5 * (front - rear) * UnitVector(s.tractor_heading_rad);
  return {centre, s.tractor_heading_rad, front + rear, geometry_.tractor_width_m};
}

Box2 TractorTrailer::TrailerBox(const TractorTrailerState& s) const {
  const double front = geometry_.trailer_front_m;  // ahead of the kingpin
  const double rear = geometry_.trailer_length_m + geometry_.trailer_rear_m;  // behind it
  const Vec2 centre = Hitch(s) + 0.5 * (front - rear) * UnitVector(s.trailer_heading_rad);
  return {centre, s.trailer_heading_rad, front + rear, geometry_.trailer_width_m};
}

}  // namespace cyclops::sim

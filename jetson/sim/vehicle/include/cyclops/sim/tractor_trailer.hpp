#pragma once

// The truck's motion: a kinematic tractor (no slip) pulling a semitrailer on an off-axle hitch
// (shared/reference/perception-and-simulation.md §4.4; Altafini's model). The reference point
// is the tractor's rear-axle (tandem) centre, where the speed is measured.
//
//   x' = v cos th0,  y' = v sin th0,  th0' = (v / L0) tan d
//   th1' = (v / L1) [ sin(th0 - th1) - (M / L0) tan d cos(th0 - th1) ]
//
// with L0 the wheelbase, M the hitch distance behind the rear axle (negative ahead of it), L1 the
// kingpin-to-trailer-axle distance. Integrated with RK4, inputs held over a step.

#include <array>

#include "cyclops/common/geometry.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::sim {

// The body's dimensions are the truck's one geometry (interfaces/truck_geometry.hpp).
using TractorTrailerGeometry = TruckGeometry;

struct TractorTrailerState {
  Vec2 rear_axle;  // tractor tandem centre
  double tractor_heading_rad = 0.0;
  double trailer_heading_rad = 0.0;

  double articulation_rad() const { return WrapAngle(tractor_heading_rad - trailer_heading_rad); }
};

// An oriented rectangle in the plane: the footprint of a body, for sensors and collisions.
struct Box2 {
  Vec2 centre;
  double heading_rad = 0.0;
  double length_m = 0.0;
  double width_m = 0.0;

  std::array<Vec2, 4> Corners() const;
  bool Contains(Vec2 p) const;
};

class TractorTrailer {
 public:
  explicit TractorTrailer(const TractorTrailerGeometry& geometry) : geometry_(geometry) {}

  const TractorTrailerGeometry& geometry() const { return geometry_; }

  // d(state)/dt at speed v (rear axle) and front-wheel steering angle d.
  std::array<double, 4> Derivative(const TractorTrailerState& state, double speed_mps,
                                   double steering_rad) const;
  // One RK4 step of dt.
  TractorTrailerState Step(const TractorTrailerState& state, double speed_mps, double steering_rad,
                           double dt_s) const;

  Vec2 Hitch(const TractorTrailerState& s) const;
  Vec2 TrailerAxle(const TractorTrailerState& s) const;
  Vec2 FrontAxle(const TractorTrailerState& s) const;
  // The centre of the trailer's rear face: what a follower's lidar ranges to.
  Vec2 TrailerRearFaceCentre(const TractorTrailerState& s) const;
  Vec2 TractorFront(const TractorTrailerState& s) const;
  Box2 TractorBox(const TractorTrailerState& s) const;
  Box2 TrailerBox(const TractorTrailerState& s) const;

 private:
  TractorTrailerGeometry geometry_;
};

}  // namespace cyclops::sim

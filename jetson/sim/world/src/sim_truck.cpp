#include "cyclops/sim/sim_truck.hpp"

namespace cyclops::sim {

TruckSpec TruckSpec::ForTruck(std::uint32_t id, std::string name) {
  TruckSpec spec;
  spec.name = std::move(name);
  spec.firmware = fw::Params::ForTruck(id);
  spec.plant =
      fw::sim::Plant::Defaults(spec.firmware.motor_a_mps_per_us2, spec.firmware.motor_b_mps_per_us,
                               spec.firmware.motor_c_mps);
  return spec;
}

SimTruck::SimTruck(const TruckSpec& spec, const SimClock& clock, std::uint64_t seed)
    : spec_(spec),
      clock_(clock),
      plant_(spec.plant),
      firmware_(std::make_unique<fw::Firmware>(
          fw::hal::Board{clock, pipe_.firmware(), plant_.esc(), plant_.servo(), plant_, watchdog_,
                         store_, cyclops_link_ResetCause_RESET_CAUSE_POWER_ON},
          spec.firmware, "sim")),
      body_(spec.geometry),
      state_(spec.start),
      lidar_(spec.lidar, seed) {
  UpdateOutline();
}

Pose2 SimTruck::LidarPose() const {
  return {
      state_.rear_axle + spec_.geometry.lidar_forward_m * UnitVector(state_.tractor_heading_rad),
      state_.tractor_heading_rad};
}

void SimTruck::Step(std::uint64_t dt_us, std::span<const Segment2> obstacles) {
  const double t_s = clock_.seconds();
  const double dt_s = static_cast<double>(dt_us) * 1e-6;
  firmware_->Poll();
  // The plant integrates to the end of the step; the body follows with the mean speed and the
  // steering angle the plant reached, held over the step.
  const std::uint64_t end_us = clock_.NowUs() + dt_us;
  const double start_speed = static_cast<double>(plant_.speed_mps());
  plant_.Advance(end_us);
  const double speed = 0.5 * (start_speed + static_cast<double>(plant_.speed_mps()));
  state_ = body_.Step(state_, speed, static_cast<double>(plant_.steering_rad()), dt_s);
  UpdateOutline();
  for (LidarScan& scan : lidar_.Step(t_s, dt_s, LidarPose(), obstacles)) {
    scans_.push_back(std::move(scan));
  }
}

std::deque<LidarScan> SimTruck::TakeScans() {
  std::deque<LidarScan> out;
  out.swap(scans_);
  return out;
}

void SimTruck::AppendSceneBoxes(std::vector<SceneBox>& out) const {
  const TractorTrailerGeometry& g = body_.geometry();
  // The trailer's body rides above its wheels; the cab is lower and darker (painted).
  constexpr double kTrailerFloorM = 0.06;
  constexpr double kCabTopM = 0.2;
  const Box2 trailer = body_.TrailerBox(state_);
  out.push_back({trailer.centre, trailer.heading_rad, trailer.length_m, trailer.width_m,
                 kTrailerFloorM, kTrailerFloorM + g.trailer_height_m, 230.0});
  const Box2 cab = body_.TractorBox(state_);
  out.push_back({cab.centre, cab.heading_rad, cab.length_m, cab.width_m, 0.02, kCabTopM, 120.0});
}

void SimTruck::UpdateOutline() {
  outline_.clear();
  for (const Box2& box : {body_.TractorBox(state_), body_.TrailerBox(state_)}) {
    const auto c = box.Corners();
    for (std::size_t i = 0; i < c.size(); ++i) {
      outline_.push_back({c[i], c[(i + 1) % c.size()]});
    }
  }
}

void SimTruck::AppendOutline(std::vector<Segment2>& out) const {
  out.insert(out.end(), outline_.begin(), outline_.end());
}

}  // namespace cyclops::sim

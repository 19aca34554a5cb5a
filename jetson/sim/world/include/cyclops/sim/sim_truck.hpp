#pragma once

// One simulated truck: its real firmware core (the OpenCR's code, host-built) on the actuator
// plant, the tractor-trailer it moves, its lidar, and the cable to its Jetson. The Jetson side
// (the truck stack, or a test) talks over link() exactly as over the serial port on a truck.

#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>

#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/ram_param_store.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/lidar.hpp"
#include "cyclops/sim/link_pipe.hpp"
#include "cyclops/sim/sim_clock.hpp"
#include "cyclops/sim/tractor_trailer.hpp"
#include "plant.hpp"

namespace cyclops::sim {

struct TruckSpec {
  std::string name;
  fw::Params firmware;             // the parameters the firmware starts with
  fw::sim::Plant::Config plant{};  // the truck's own actuators (may differ from the parameters)
  TractorTrailerGeometry geometry;
  TractorTrailerState start;
  LidarConfig lidar;  // mounted at geometry.lidar_forward_m

  // Truck `id` (0 LV, 1 FV1, ...) with the paper's Table II map on both sides.
  static TruckSpec ForTruck(std::uint32_t id, std::string name);
};

class SimTruck {
 public:
  SimTruck(const TruckSpec& spec, const SimClock& clock, std::uint64_t seed);
  SimTruck(const SimTruck&) = delete;
  SimTruck& operator=(const SimTruck&) = delete;

  const std::string& name() const { return spec_.name; }
  const TruckSpec& spec() const { return spec_; }
  ByteStream& link() { return pipe_.host(); }
  LinkPipe& pipe() { return pipe_; }

  // The firmware runs what is due, the plant and the body move by dt, and the lidar fires the
  // beams of that interval against `obstacles` (the other trucks' bodies and any walls).
  void Step(std::uint64_t dt_us, std::span<const Segment2> obstacles);

  const TractorTrailer& body() const { return body_; }
  const TractorTrailerState& state() const { return state_; }
  const fw::sim::Plant& plant() const { return plant_; }
  const fw::Firmware& firmware() const { return *firmware_; }
  Pose2 LidarPose() const;
  // Scans completed since the last call.
  std::deque<LidarScan> TakeScans();
  // The truck's outline as segments (tractor and trailer), for the others' lidars.
  void AppendOutline(std::vector<Segment2>& out) const;
  // Its bodies as the others' cameras see them: the white trailer box and the cab.
  void AppendSceneBoxes(std::vector<SceneBox>& out) const;

 private:
  struct NoWatchdog final : fw::hal::Watchdog {
    void Kick() override {}
  };

  TruckSpec spec_;
  const SimClock& clock_;
  LinkPipe pipe_;
  fw::sim::Plant plant_;
  NoWatchdog watchdog_;
  fw::RamParamStore store_;  // the OpenCR's flash, lost with the run
  std::unique_ptr<fw::Firmware> firmware_;
  TractorTrailer body_;
  TractorTrailerState state_;
  // The outline at state_, kept with it: every other truck's lidar reads it every step.
  std::vector<Segment2> outline_;
  void UpdateOutline();
  LidarSimulator lidar_;
  std::deque<LidarScan> scans_;
};

}  // namespace cyclops::sim

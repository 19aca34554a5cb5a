#pragma once

// What a scenario's trucks are made of as a run sets them up: where each starts on the road,
// its camera, its perception's configuration.

#include <cstddef>
#include <vector>

#include "cyclops/common/geometry.hpp"
#include "cyclops/perception/swept_path.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/sim_truck.hpp"
#include "cyclops/sim/track.hpp"
#include "cyclops/truck/truck_perception.hpp"

namespace cyclops::sim {

// The preview point: 1.04 m ahead of the lidar in the original calibration
// (shared/reference/original-implementation.md 2.6).
inline constexpr double kPreviewAheadOfLidarM = 1.04;

// Truck `i`'s camera: each truck its own calibration of the original lens (the three were
// fitted apart), or the wide lens.
CameraConfig CameraConfigFor(const Scenario& scenario, std::size_t i);

// The truck's perception for its simulated camera (perfectly calibrated: the detector's
// calibration is the renderer's) and lidar.
truck::TruckPerceptionConfig PerceptionOf(const Scenario& scenario, const CameraConfig& camera,
                                          const TruckSpec& spec, bool leader);

// Each truck's rear axle at t 0, as arc length along the road: the leader at start_s_m, each
// follower behind its predecessor by that one's rear axle to its trailer's rear face, the
// gap, and this truck's lidar ahead of its rear axle (straight-line lengths along the lane).
std::vector<double> StartArcLengths(const Scenario& sc);

// Each truck's specification with its pose at t 0 in the scenario's lane.
std::vector<TruckSpec> StartSpecs(const Scenario& sc, const Road& road, const Lane& lane);

// Each obstacle's centre on the road.
std::vector<Vec2> ObstaclePlaces(const Scenario& scenario, const Road& road, const Lane& lane);

}  // namespace cyclops::sim

#include "truck_setup.hpp"

#include <algorithm>
#include <string>

#include "cyclops/sim/obstacle_footprint.hpp"

namespace cyclops::sim {
CameraConfig CameraConfigFor(const Scenario& scenario, std::size_t i) {
  CameraConfig config;
  config.noise_dn = scenario.camera.noise_dn;
  config.exposure = scenario.camera.exposure;
  config.blur_px = scenario.camera.blur_px;
  config.intrinsics =
      scenario.camera.lens == "original"
          ? CameraIntrinsics::OriginalTruck(static_cast<int>(std::min(scenario.trucks[i].id, 2u)))
          : CameraIntrinsics::WideLens();
  return config;
}

truck::TruckPerceptionConfig PerceptionOf(const Scenario& scenario, const CameraConfig& camera,
                                          const TruckSpec& spec, bool leader) {
  truck::TruckPerceptionConfig c;
  c.camera.kind = perception::BirdsEyeCalibration::Kind::kMount;
  c.camera.intrinsics = camera.intrinsics;
  const auto& m = camera.mount;
  c.camera.pose = {m.forward_m, m.left_m, m.height_m, m.pitch_down_rad, m.yaw_rad, m.roll_rad};
  c.lane.preview_m = spec.geometry.lidar_forward_m + kPreviewAheadOfLidarM;
  c.lane.roi_mode = scenario.perception.roi;
  c.geometry = spec.geometry;
  c.lidar_min_range_m = spec.lidar.min_range_m;
  c.lidar_max_range_m = spec.lidar.max_range_m;
  c.health_gates_lane = scenario.perception.camera_health;
  c.original_detector = scenario.perception.detector == "original";
  if (leader) {
    c.obstacle_path = perception::SweptPathParams{};
  }
  return c;
}

std::vector<double> StartArcLengths(const Scenario& sc) {
  std::vector<double> starts;
  starts.reserve(sc.trucks.size());
  double s = sc.start_s_m;
  for (std::size_t i = 0; i < sc.trucks.size(); ++i) {
    if (i > 0) {
      const TruckGeometry g = sc.GeometryOf(i - 1);
      const double rear_overhang = g.trailer_length_m + g.hitch_offset_m + g.trailer_rear_m;
      s -= rear_overhang + sc.initial_gap_m + sc.GeometryOf(i).lidar_forward_m;
    }
    starts.push_back(s);
  }
  return starts;
}

std::vector<TruckSpec> StartSpecs(const Scenario& sc, const Road& road, const Lane& lane) {
  std::vector<TruckSpec> specs;
  specs.reserve(sc.trucks.size());
  const std::vector<double> starts = StartArcLengths(sc);
  for (std::size_t i = 0; i < sc.trucks.size(); ++i) {
    TruckSpec spec = TruckSpec::ForTruck(sc.trucks[i].id, sc.trucks[i].name);
    spec.geometry = sc.GeometryOf(i);
    const double s = starts[i];
    const Pose2 centre = road.PoseAt(s);
    spec.start.rear_axle = road.PointAt(s, lane.offset_m);
    spec.start.tractor_heading_rad = centre.heading_rad;
    const double trailer_s = s - (spec.geometry.trailer_length_m + spec.geometry.hitch_offset_m);
    spec.start.trailer_heading_rad = road.PoseAt(trailer_s).heading_rad;
    specs.push_back(spec);
  }
  return specs;
}

std::vector<Vec2> ObstaclePlaces(const Scenario& scenario, const Road& road, const Lane& lane) {
  std::vector<Vec2> places;
  places.reserve(scenario.obstacles.size());
  for (const ObstacleSpec& o : scenario.obstacles) {
    places.push_back(ObstacleFootprint(o, road, lane).centre);
  }
  return places;
}

}  // namespace cyclops::sim

#include "camera_rig.hpp"

#include "cyclops/sim/runner.hpp"
#include "cyclops/sim/sim_truck.hpp"

namespace cyclops::sim {

CameraRig::CameraRig(const Track& track, std::uint64_t seed)
    : paint_(std::make_unique<PaintMap>(track)),
      floor_(std::make_unique<FloorTexture>(*paint_, FloorLook{}, seed)),
      far_floor_(std::make_unique<FloorTexture>(*paint_, FloorLook{}, seed, FloorDetail::Far())) {}

void CameraRig::Add(const CameraConfig& config, std::uint64_t seed) {
  // Trucks with the same camera share its tables (the original trucks' lenses differ).
  if (!cameras_.empty() && config == cameras_.front()->config()) {
    cameras_.push_back(std::make_unique<CameraRenderer>(cameras_.front()->Twin(seed)));
  } else {
    cameras_.push_back(std::make_unique<CameraRenderer>(
        config, *floor_, seed, FarFloor{far_floor_.get(), FarFloorFrom(config)}));
  }
}

Status CameraRig::SetRegion(std::size_t i, const cv::Mat& mask) {
  return cameras_[i]->SetRegion(mask);
}

const cv::Mat& CameraRig::Take(std::size_t i, const World& world, bool whole_frame) {
  boxes_.clear();
  const Vec2 me = world.truck(i).state().rear_axle;
  for (std::size_t j = 0; j < world.size(); ++j) {
    // Beyond the floor's rendered extent nothing is drawn anyway.
    if (j != i && (world.truck(j).state().rear_axle - me).Norm() < 10.0) {
      world.truck(j).AppendSceneBoxes(boxes_);
    }
  }
  world.AppendObstacleSceneBoxes(boxes_);
  const auto& s = world.truck(i).state();
  return cameras_[i]->RenderFrame({s.rear_axle, s.tractor_heading_rad}, boxes_, whole_frame);
}

}  // namespace cyclops::sim

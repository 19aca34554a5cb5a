#pragma once

// Every truck's camera in a run: one painted floor that all of them see (at full detail near
// them, less far away), a renderer per truck, and what is in view of each.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/floor_texture.hpp"
#include "cyclops/sim/paint_map.hpp"
#include "cyclops/sim/track.hpp"
#include "cyclops/sim/world.hpp"

namespace cyclops::sim {

class CameraRig {
 public:
  // The track must outlive the rig.
  CameraRig(const Track& track, std::uint64_t seed);

  // The next truck's camera (trucks in the scenario's order).
  void Add(const CameraConfig& config, std::uint64_t seed);
  // Draws only what truck `i`'s perception reads (CameraRenderer::SetRegion).
  [[nodiscard]] Status SetRegion(std::size_t i, const cv::Mat& mask);

  // The frame truck `i`'s camera takes of the world now; valid until its next one.
  const cv::Mat& Take(std::size_t i, const World& world, bool whole_frame);

 private:
  std::unique_ptr<PaintMap> paint_;
  std::unique_ptr<FloorTexture> floor_;      // one floor, seen by every camera
  std::unique_ptr<FloorTexture> far_floor_;  // and the same where it is far from them
  std::vector<std::unique_ptr<CameraRenderer>> cameras_;
  std::vector<SceneBox> boxes_;  // Take's scratch
};

}  // namespace cyclops::sim

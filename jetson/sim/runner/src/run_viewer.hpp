#pragma once

// A lock-step run as the field's viewers see it (docs/viewers.md): the track's lines once, each
// truck's pose and box, the centre's commands, and every truck's own channels (truck_viewer.hpp),
// on the channels a live platoon uses, stamped with the run's time. A ViewerWriter does the
// writing, off the run's thread.

#include <cstddef>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "cyclops/interfaces/messages.hpp"
#include "cyclops/sim/lidar.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/viewer_options.hpp"
#include "cyclops/sim/world.hpp"
#include "cyclops/truck/truck_perception.hpp"
#include "truck_viewer.hpp"
#include "viewer_writer.hpp"

namespace cyclops::sim {

class RunViewer {
 public:
  RunViewer(const Scenario& scenario, const World& world, comms::viewer::ViewerSink& sink,
            const ViewerOptions& options);

  void OnState(std::size_t truck, double t_s, const PlatoonState& state);
  // A truck whose program is gone (a crashed Jetson) is shown in no mode.
  void OnNoProgram(std::size_t truck) { trucks_[truck].Forget(); }
  void OnCommand(double t_s, const CenterCommand& command);
  // A revolution as the truck received it (after any fault), stamped when it completed.
  void OnScan(std::size_t truck, double completed_s, const LidarScan& scan);
  bool WantsFrame(std::size_t truck, double t_s) const { return trucks_[truck].WantsFrame(t_s); }
  // A frame, and its lane picture drawn from what `perception` (if any) saw of it.
  void OnFrame(std::size_t truck, double t_s, const cv::Mat& frame,
               const truck::TruckPerception* perception);
  // After every world step: the poses and boxes, at scene_hz.
  void OnWorld(double t_s);
  // Returns once everything is written.
  void Finish() { writer_.Finish(); }
  ViewerRecord written() const { return writer_.written(); }

 private:
  void WriteTrack();

  const Scenario& scenario_;
  const World& world_;
  ViewerOptions options_;
  ViewerWriter writer_;
  comms::viewer::ChannelId track_;
  comms::viewer::ChannelId scene_;
  comms::viewer::ChannelId tf_;
  comms::viewer::ChannelId events_;
  comms::viewer::ChannelId command_;
  std::vector<TruckViewer> trucks_;
  double next_scene_s_ = 0.0;
};

}  // namespace cyclops::sim

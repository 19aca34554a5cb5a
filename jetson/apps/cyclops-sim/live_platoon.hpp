#pragma once

// `cyclops-sim run --live`: a lock-step run paced to the wall clock and joined to the platoon
// network, so that cyclops-center and its dashboard watch the simulated trucks (their states
// and mode changes, as a real truck publishes them) and command them (the centre's commands
// replace the scenario's schedule from the first one). For the centre's map and pictures it
// also publishes where every truck is (the simulator's truth, as a motion-capture system on a
// real track would) and each truck's lane detector's picture, a few times a second.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/comms/platoon/dds_transport.hpp"
#include "cyclops/sim/runner.hpp"
#include "wall_pacer.hpp"

namespace cyclops::apps {

class LivePlatoon final : public sim::LiveLink {
 public:
  // `truck_ids`: the scenario's, in its order. With `credentials` (a directory, as
  // scripts/platoon-credentials.sh makes it) the run joins the secured platoon as its leader
  // (one DDS Security identity a process) and signs each truck's states with its own key.
  static Result<std::unique_ptr<LivePlatoon>> Create(const comms::platoon::DdsOptions& options,
                                                     const std::vector<std::uint32_t>& truck_ids,
                                                     const std::string& credentials = "");

  void Pace(double sim_s) override;
  void OnState(std::size_t truck, const PlatoonState& state) override;
  std::optional<CenterCommand> TakeCommand() override;
  void OnWorld(double t_s, const sim::World& world) override;
  bool WantsLanePicture(std::size_t truck, double t_s) const override;
  void OnLanePicture(std::size_t truck, double t_s, const cv::Mat& picture) override;

  static constexpr double kPoseHz = 10.0;
  static constexpr double kPictureHz = 2.0;

  std::uint64_t commands_taken() const { return commands_taken_; }

 private:
  LivePlatoon() = default;

  std::unique_ptr<comms::platoon::PlatoonNode> node_;
  SteadyClock clock_;
  std::vector<std::unique_ptr<comms::platoon::DdsPlatoonTransport>> trucks_;
  WallPacer pacer_;
  std::int64_t newest_command_ns_ = 0;
  std::uint64_t commands_taken_ = 0;
  std::vector<std::uint32_t> truck_ids_;
  double next_pose_s_ = 0.0;
  std::vector<double> next_picture_s_;
};

}  // namespace cyclops::apps

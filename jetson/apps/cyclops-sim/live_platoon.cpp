#include "live_platoon.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cyclops/sim/world.hpp"

namespace cyclops::apps {

using comms::platoon::DdsPlatoonTransport;
using comms::platoon::PlatoonNode;

Result<std::unique_ptr<LivePlatoon>> LivePlatoon::Create(
    const comms::platoon::DdsOptions& options, const std::vector<std::uint32_t>& truck_ids,
    const std::string& credentials) {
  std::unique_ptr<LivePlatoon> live(new LivePlatoon());
  std::vector<std::shared_ptr<const comms::platoon::PlatoonCredentials>> signers;
  comms::platoon::DdsOptions secured = options;
  for (const std::uint32_t id : truck_ids) {
    if (credentials.empty()) {
      signers.push_back(nullptr);
      continue;
    }
    auto own = comms::platoon::PlatoonCredentials::Load(credentials, comms::platoon::TruckName(id));
    if (!own.ok()) {
      return own.status();
    }
    signers.push_back(*own);
  }
  if (!credentials.empty() && !signers.empty()) {
    // Cyclone takes one DDS Security identity per domain and process: the simulator joins as
    // its leader, a truck's member, and signs each truck's states with that truck's key.
    secured = comms::platoon::Secured(options, *signers.front());
  }
  auto node = PlatoonNode::Create(secured);
  if (!node.ok()) {
    return node.status();
  }
  live->node_ = std::move(node).value();
  for (std::size_t i = 0; i < truck_ids.size(); ++i) {
    live->trucks_.push_back(std::make_unique<DdsPlatoonTransport>(*live->node_, live->clock_,
                                                                  truck_ids[i], signers[i]));
  }
  live->truck_ids_ = truck_ids;
  live->next_picture_s_.assign(truck_ids.size(), 0.0);
  return live;
}

void LivePlatoon::Pace(double sim_s) {
  pacer_.Pace(sim_s);
}

void LivePlatoon::OnState(std::size_t truck, const PlatoonState& state) {
  if (truck < trucks_.size()) {
    trucks_[truck]->Publish(state);
  }
}

std::optional<CenterCommand> LivePlatoon::TakeCommand() {
  std::optional<CenterCommand> newest;
  for (const auto& r : node_->TakeCommands()) {
    if (r.data.stamp_ns <= newest_command_ns_) {
      continue;
    }
    auto command = comms::platoon::FromWire(r.data, 0, clock_.Now());
    if (!command.ok()) {
      // Not silent: a centre sending what no truck would take should hear of it in the log.
      std::fprintf(stderr, "cyclops-sim: live: a command refused: %s\n",
                   command.status().message().c_str());
      continue;
    }
    newest_command_ns_ = r.data.stamp_ns;
    newest = *command;
    ++commands_taken_;
  }
  (void)node_->TakeStates();  // the simulated trucks hear each other in the simulator
  (void)node_->TakeEvents();
  return newest;
}

void LivePlatoon::OnWorld(double t_s, const sim::World& world) {
  if (t_s < next_pose_s_) {
    return;
  }
  next_pose_s_ = t_s + 1.0 / kPoseHz - 1e-9;
  const std::int64_t now_ns = comms::platoon::WallClockNs();
  for (std::size_t i = 0; i < world.size() && i < truck_ids_.size(); ++i) {
    const sim::SimTruck& t = world.truck(i);
    const sim::TractorTrailerState& s = t.state();
    const sim::Box2 cab = t.body().TractorBox(s);
    const sim::Box2 trailer = t.body().TrailerBox(s);
    comms::platoon::WirePose pose{};
    pose.truck_id = truck_ids_[i];
    pose.stamp_ns = now_ns;
    pose.rear_axle_x_m = s.rear_axle.x_m;
    pose.rear_axle_y_m = s.rear_axle.y_m;
    pose.tractor_heading_rad = s.tractor_heading_rad;
    pose.tractor_x_m = cab.centre.x_m;
    pose.tractor_y_m = cab.centre.y_m;
    pose.tractor_length_m = cab.length_m;
    pose.tractor_width_m = cab.width_m;
    pose.trailer_x_m = trailer.centre.x_m;
    pose.trailer_y_m = trailer.centre.y_m;
    pose.trailer_heading_rad = trailer.heading_rad;
    pose.trailer_length_m = trailer.length_m;
    pose.trailer_width_m = trailer.width_m;
    std::snprintf(pose.source, sizeof pose.source, "simulator");
    (void)node_->Write(pose);  // best effort: a lost pose is replaced a tenth of a second on
  }
}

bool LivePlatoon::WantsLanePicture(std::size_t truck, double t_s) const {
  return truck < next_picture_s_.size() && t_s >= next_picture_s_[truck];
}

void LivePlatoon::OnLanePicture(std::size_t truck, double t_s, const cv::Mat& picture) {
  next_picture_s_[truck] = std::max(next_picture_s_[truck] + 1.0 / kPictureHz, t_s);
  // Half size: a preview on a dashboard, small enough for a lossy platoon network.
  cv::Mat small;
  cv::resize(picture, small, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 70});
  (void)node_->WritePreview(truck_ids_[truck], comms::platoon::WallClockNs(), jpeg);
}

}  // namespace cyclops::apps

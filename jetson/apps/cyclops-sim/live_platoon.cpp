#include "live_platoon.hpp"

#include <cstdio>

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

}  // namespace cyclops::apps

#include "live_platoon.hpp"

#include <cstdio>

namespace cyclops::apps {

using comms::platoon::DdsPlatoonTransport;
using comms::platoon::PlatoonNode;

LivePlatoon::LivePlatoon(std::unique_ptr<PlatoonNode> node) : node_(std::move(node)) {}

Result<std::unique_ptr<LivePlatoon>> LivePlatoon::Create(
    const comms::platoon::DdsOptions& options, const std::vector<std::uint32_t>& truck_ids) {
  auto node = PlatoonNode::Create(options);
  if (!node.ok()) {
    return node.status();
  }
  std::unique_ptr<LivePlatoon> live(new LivePlatoon(std::move(node).value()));
  for (const std::uint32_t id : truck_ids) {
    live->trucks_.push_back(std::make_unique<DdsPlatoonTransport>(*live->node_, live->clock_, id));
  }
  return live;
}

void LivePlatoon::Pace(double sim_s) {
  pacer_.Pace(sim_s);
}

void LivePlatoon::OnState(std::size_t truck, const truck::PlatoonState& state) {
  if (truck < trucks_.size()) {
    trucks_[truck]->Publish(state);
  }
}

std::optional<truck::CenterCommand> LivePlatoon::TakeCommand() {
  std::optional<truck::CenterCommand> newest;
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

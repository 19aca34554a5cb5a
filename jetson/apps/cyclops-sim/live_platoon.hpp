#pragma once

// `cyclops-sim run --live`: a lock-step run paced to the wall clock and joined to the platoon
// network, so that cyclops-center and its dashboard watch the simulated trucks (their states
// and mode changes, as a real truck publishes them) and command them (the centre's commands
// replace the scenario's schedule from the first one).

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

  std::uint64_t commands_taken() const { return commands_taken_; }

 private:
  LivePlatoon() = default;

  std::unique_ptr<comms::platoon::PlatoonNode> node_;
  SteadyClock clock_;
  std::vector<std::unique_ptr<comms::platoon::DdsPlatoonTransport>> trucks_;
  WallPacer pacer_;
  std::int64_t newest_command_ns_ = 0;
  std::uint64_t commands_taken_ = 0;
};

}  // namespace cyclops::apps

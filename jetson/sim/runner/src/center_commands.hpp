#pragma once

// The control centre of a run: the scenario's schedule of targets, with the emergency stop a
// fault may press, or, once an outside centre has spoken (a live run's), that centre's command.
// Each command is numbered on, and stamped when it is sent.

#include <cstdint>
#include <optional>

#include "cyclops/common/clock.hpp"
#include "cyclops/interfaces/messages.hpp"
#include "cyclops/sim/scenario.hpp"

namespace cyclops::sim {

class CenterCommands {
 public:
  // The scenario must outlive the centre.
  explicit CenterCommands(const Scenario& scenario) : scenario_(scenario) {}

  // From now on the outside centre's `command` is sent (until it gives another).
  void TakeOver(const CenterCommand& command) { outside_ = command; }
  bool outside() const { return outside_.has_value(); }

  // The command to send at `t_s`; `fault_estop`: a fault presses the emergency stop.
  CenterCommand Next(double t_s, TimePoint stamp, bool fault_estop);

 private:
  const Scenario& scenario_;
  std::optional<CenterCommand> outside_;
  std::uint32_t sequence_ = 0;
  bool ever_stopped_ = false;
};

}  // namespace cyclops::sim

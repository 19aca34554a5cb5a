#include "center_commands.hpp"

namespace cyclops::sim {

CenterCommand CenterCommands::Next(double t_s, TimePoint stamp, bool fault_estop) {
  CenterCommand c;
  if (outside_) {
    c = *outside_;  // renumbered and stamped on the sim's clock
    c.sequence = ++sequence_;
    c.stamp = stamp;
    return c;
  }
  const Scenario::Targets targets = scenario_.TargetsAt(t_s);
  c.sequence = ++sequence_;
  c.stamp = stamp;
  c.target_speed_mps = targets.speed_mps;
  c.target_gap_m = targets.gap_m;
  c.emergency_stop = targets.emergency_stop || fault_estop;
  ever_stopped_ = ever_stopped_ || c.emergency_stop;
  c.clear_emergency_stop = ever_stopped_ && !c.emergency_stop;
  return c;
}

}  // namespace cyclops::sim

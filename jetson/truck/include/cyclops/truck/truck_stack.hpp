#pragma once

// The truck stack: everything cyclops-truck runs between perception and the firmware link, in
// one object that the on-truck program and the simulator drive alike. Estimates and messages
// come in through the On* calls, Poll services the OpenCR link, ControlStep runs one control
// cycle (paper Fig. 2): the monitors, the simplex supervisor's decision, the leader's speed
// profile with emergency braking or the follower's gap control, lane keeping or the
// trailer-follow safety controller; state() is what goes out on V2V.
//
// Every input has an age limit; a stale input is a fault, never a value used silently. What
// each fault does is the supervisor's (control/supervisor/supervisor.hpp).

#include <cstdint>
#include <optional>
#include <vector>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/control/lateral/lane_keeping.hpp"
#include "cyclops/control/lateral/path_memory.hpp"
#include "cyclops/control/lateral/trailer_follow.hpp"
#include "cyclops/control/longitudinal/emergency_braking.hpp"
#include "cyclops/control/longitudinal/gap_controller.hpp"
#include "cyclops/control/longitudinal/speed_profile.hpp"
#include "cyclops/control/supervisor/link_latency.hpp"
#include "cyclops/control/supervisor/link_quality.hpp"
#include "cyclops/control/supervisor/supervisor.hpp"
#include "cyclops/interfaces/messages.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops::truck {

struct TruckStackConfig {
  std::uint32_t truck_id = 0;        // 0 leads
  std::uint32_t predecessor_id = 0;  // followers: whose V2V feeds the gap control
  TruckGeometry geometry;
  PlatoonLimits limits;
  control::LaneKeepingParams lane_keeping;
  control::TrailerFollowParams trailer_follow;
  control::PathMemoryParams path_memory;
  control::GapControllerParams gap;
  control::SpeedProfileParams profile;
  control::EmergencyBrakingParams braking;
  control::SupervisorParams supervisor;
  comms::OpencrLinkConfig link;

  Duration lane_timeout = std::chrono::milliseconds(250);
  Duration camera_timeout = std::chrono::milliseconds(250);
  // How long camera health takes to call a fault (its longest latency, the freeze's): the lane
  // seen in that time is forgotten when it does, for a frozen camera's repeats show a lane
  // that moves with the truck.
  Duration camera_fault_latency = std::chrono::milliseconds(350);
  Duration lidar_timeout = std::chrono::milliseconds(350);
  Duration trailer_timeout = std::chrono::milliseconds(350);
  Duration predecessor_timeout = std::chrono::milliseconds(500);
  // A predecessor heard from at 30 Hz and silent for longer than this may have stopped on its
  // own (its V2V is the first to go when its Jetson crashes): the follower plans on its throttle
  // being cut. Four states in a row must go missing, which a link losing 20% of them does
  // about once in 20 s.
  Duration predecessor_late = std::chrono::milliseconds(150);
  // For this long after that the follower coasts on the assumption; then the lidar (its view of
  // the predecessor's speed and deceleration, SensedPredecessorReference) says: two scans.
  Duration predecessor_confirm = std::chrono::milliseconds(200);
  // How a truck's speed follows its reference when it slows: coasting, with this time constant
  // (the ESCs cannot brake; the plant's coast lag). The lidar's view of a slowing predecessor
  // is turned into the reference it drives on with it.
  double predecessor_stop_lag_s = 0.8;
  // The predecessor's V2V loss rate, from its sequence numbers; a silence beyond
  // predecessor_timeout is an outage, not loss.
  control::LinkQualityParams predecessor_link;
  // How old its states are on arrival (the sending instant on this truck's clock).
  control::LinkLatencyParams predecessor_latency;
  Duration center_timeout = std::chrono::milliseconds(1500);
  double min_lane_confidence = 0.2;
  // The gap reference moves at most this fast (a V2V loss widening it, a new target), so
  // that a change of spacing is a gentle manoeuvre rather than a step for the PD.
  double gap_reference_rate_mps = 0.15;

  // The defaults for truck `id`: the original trucks' lane-keeping gains, the paper's gap gains.
  static TruckStackConfig ForTruck(std::uint32_t id);
  bool leader() const { return truck_id == 0; }
};

// Its own scalars (the ages, the predecessor's stop lag), the section `truck_stack`
// (docs/params.md lists them); the modules' parameters have their own sections.
const ParamTable<TruckStackConfig>& TruckStackParamTable();

class TruckStack {
 public:
  TruckStack(TruckStackConfig config, ByteStream& link, const Clock& clock);

  void OnLane(const LaneEstimate& lane) { lane_ = lane; }
  void OnCamera(const CameraReport& camera) { camera_ = camera; }
  void OnLidar(const LidarReport& report);
  // Every other member's V2V state; the predecessor's feeds the gap control.
  void OnPlatoonState(const PlatoonState& state);
  void OnCenter(const CenterCommand& command);

  // Reads and writes the firmware link; call often (every millisecond in the simulator).
  void Poll() { link_.Poll(); }
  // One control cycle of `dt_s`.
  void ControlStep(double dt_s);
  // Stops the truck for good: a controlled stop (the platoon is asked to stop too), then the
  // drive is released so that the firmware disarms. Acknowledged once the firmware reports
  // that it stands disarmed (or e-stopped).
  void BeginShutdown() { shutdown_ = true; }
  bool shutdown_acknowledged() const;

  const PlatoonState& state() const { return state_; }
  Mode mode() const { return state_.mode; }
  const control::SupervisorDecision& decision() const { return decision_; }
  const control::LinkQuality& predecessor_link() const { return predecessor_link_; }
  const control::LinkLatency& predecessor_latency() const { return predecessor_latency_; }
  // Every mode change since start, with its cause.
  const std::vector<control::ModeTransition>& transitions() const { return transitions_; }
  double steer_rad() const { return steer_rad_; }
  double gap_reference_m() const { return gap_reference_m_; }
  // The members asking the platoon to stop now, by truck id: who a platoon_stop fault is for.
  std::vector<std::uint32_t> stop_requesters() const;
  const comms::OpencrLink& link() const { return link_; }
  const TruckStackConfig& config() const { return config_; }
  // Speed from the firmware's latest telemetry; 0 while none has arrived.
  double measured_speed_mps() const;

 private:
  struct Member {
    std::uint32_t id = 0;
    std::uint32_t sequence = 0;
    bool stop_platoon = false;
  };

  bool Fresh(const std::optional<TimePoint>& stamp, Duration timeout, TimePoint now) const;
  // Odometry into the path memory, and the lane it has seen since the last cycle.
  void Remember(TimePoint now, double dt_s, double speed_mps);
  control::SupervisorInputs Monitor(TimePoint now, double speed_mps);
  double Longitudinal(TimePoint now, double dt_s, double speed_mps, double target_gap_m);
  void Lateral(double dt_s, double speed_mps);
  void Actuate(double reference_mps);

  TruckStackConfig config_;
  const Clock& clock_;
  comms::OpencrLink link_;
  control::LaneKeeping lane_keeping_;
  control::TrailerFollow trailer_follow_;
  control::PathMemory path_;
  std::optional<TimePoint> remembered_lane_;  // the stamp of the last lane put in path_
  bool camera_was_healthy_ = true;
  control::GapController gap_;
  control::SpeedProfile profile_;
  control::EmergencyBraking braking_;
  control::Supervisor supervisor_;
  control::LinkQuality predecessor_link_;
  control::LinkLatency predecessor_latency_;

  std::optional<LaneEstimate> lane_;
  std::optional<CameraReport> camera_;
  std::optional<TimePoint> lidar_stamp_;
  std::optional<TrailerEstimate> ahead_;
  std::optional<PlatoonState> predecessor_;
  std::optional<TimePoint> predecessor_received_;
  std::vector<Member> members_;
  std::optional<CenterCommand> center_;
  std::optional<TimePoint> center_received_;
  bool ahead_pending_ = false;
  bool estop_latched_ = false;
  bool link_estopped_ = false;
  bool shutdown_ = false;
  bool drive_released_ = false;

  control::SupervisorDecision decision_;
  std::vector<control::ModeTransition> transitions_;
  control::BrakingDecision braking_decision_;
  double lane_keeping_error_m_ = 0.0;
  double reference_mps_ = 0.0;
  double steer_rad_ = 0.0;
  double gap_reference_m_ = 0.0;
  PlatoonState state_;
};

}  // namespace cyclops::truck

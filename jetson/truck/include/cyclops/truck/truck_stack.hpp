#pragma once

// The truck stack: everything cyclops-truck runs between perception and the firmware link, in
// one object that the on-truck program and the simulator drive alike. Estimates and messages
// come in through the On* calls, Poll services the OpenCR link, ControlStep runs one control
// cycle (paper Fig. 2): the leader's speed profile or the follower's gap control, lane
// keeping, and the mode it runs in; state() is what goes out on V2V.
//
// Every input has an age limit; a stale input is a fault, never a value used silently. Until
// the simplex supervisor lands (its own issue) the response is simple and safe: a lost lane,
// gap, firmware or centre brings the truck to a controlled stop (SAFE_STOP); a lost
// predecessor makes a follower drop the V2V feed-forward and hold a wider gap on its lidar
// alone (DEGRADED); the centre's e-stop latches EMERGENCY_STOP through the firmware.

#include <cstdint>
#include <optional>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/control/gap_controller.hpp"
#include "cyclops/control/lane_keeping.hpp"
#include "cyclops/control/speed_profile.hpp"
#include "cyclops/truck/messages.hpp"

namespace cyclops::truck {

struct TruckStackConfig {
  std::uint32_t truck_id = 0;  // 0 leads
  control::LaneKeepingParams lane_keeping;
  control::GapControllerParams gap;
  control::SpeedProfileParams profile;
  comms::OpencrLinkConfig link;

  Duration lane_timeout = std::chrono::milliseconds(250);
  Duration trailer_timeout = std::chrono::milliseconds(350);
  Duration predecessor_timeout = std::chrono::milliseconds(500);
  Duration center_timeout = std::chrono::milliseconds(1500);
  double safe_stop_decel_mps2 = 0.5;
  // Without the predecessor's V2V: the gap reference is multiplied by this.
  double sensor_only_gap_factor = 1.5;

  // The defaults for truck `id`: the original trucks' lane-keeping gains, the paper's gap gains.
  static TruckStackConfig ForTruck(std::uint32_t id);
  bool leader() const { return truck_id == 0; }
};

class TruckStack {
 public:
  TruckStack(TruckStackConfig config, ByteStream& link, const Clock& clock);

  void OnLane(const LaneEstimate& lane) { lane_ = lane; }
  void OnTrailer(const TrailerEstimate& trailer);
  void OnPredecessor(const PlatoonState& state);
  void OnCenter(const CenterCommand& command);

  // Reads and writes the firmware link; call often (every millisecond in the simulator).
  void Poll() { link_.Poll(); }
  // One control cycle of `dt_s`.
  void ControlStep(double dt_s);

  const PlatoonState& state() const { return state_; }
  Mode mode() const { return state_.mode; }
  double steer_rad() const { return steer_rad_; }
  double gap_reference_m() const { return gap_reference_m_; }
  const comms::OpencrLink& link() const { return link_; }
  const TruckStackConfig& config() const { return config_; }
  // Speed from the firmware's latest telemetry; 0 while none has arrived.
  double measured_speed_mps() const;

 private:
  bool Fresh(const std::optional<TimePoint>& stamp, Duration timeout, TimePoint now) const;
  std::uint32_t Faults(TimePoint now) const;
  double LeaderReference(double dt_s, bool stopping);
  double FollowerReference(bool sensor_only);

  TruckStackConfig config_;
  const Clock& clock_;
  comms::OpencrLink link_;
  control::LaneKeeping lane_keeping_;
  control::GapController gap_;
  control::SpeedProfile profile_;

  std::optional<LaneEstimate> lane_;
  std::optional<TrailerEstimate> trailer_;
  std::optional<PlatoonState> predecessor_;
  std::optional<CenterCommand> center_;
  std::optional<TimePoint> predecessor_received_;
  std::optional<TimePoint> center_received_;
  bool trailer_pending_ = false;
  bool estop_latched_ = false;
  bool link_estopped_ = false;
  // A truck boots stopped and leaves SAFE_STOP once every input it needs is there, its
  // predecessor's V2V included; a wider sensor-only gap is for a truck already under way.
  bool safe_stop_latched_ = true;
  double lateral_error_m_ = 0.0;

  double reference_mps_ = 0.0;
  double steer_rad_ = 0.0;
  double gap_reference_m_ = 0.0;
  PlatoonState state_;
};

}  // namespace cyclops::truck

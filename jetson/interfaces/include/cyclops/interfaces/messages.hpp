#pragma once

// What the layers exchange, in SI units and stamped with the time it was measured or sent:
// perception's lane and trailer estimates (made by perception, read by control and the truck
// stack), V2V state from the predecessor, and the control centre's command. The platoon network
// (comms/platoon, DDS) carries PlatoonState and CenterCommand; the simulator feeds them through
// its network model. No OpenCV, DDS or device types here: every layer may depend on this.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "cyclops/common/clock.hpp"
#include "cyclops/interfaces/modes.hpp"

namespace cyclops {

struct LaneEstimate {
  double preview_m = 1.34;         // where the preview point is, ahead of the rear axle
  double preview_error_m = 0.0;    // e_L: the truck's offset from the lane's centre path
  double heading_error_rad = 0.0;  // θ: the truck's heading relative to the path
  double curvature_per_m = 0.0;
  double confidence = 1.0;  // 0..1
  TimePoint stamp{};

  // The truck's offset from the centre path at its rear axle (left positive), carried back
  // from the preview point along the path: the path's offset there is e_L, its slope -tan θ and
  // its curvature κ, so at the axle it is e_L - x_L·tan θ - κ·x_L²/2. This is what a person
  // means by the truck's lateral error; the lane-keeping law's e omits the curvature's term and
  // carries e_L back over its own L, so in a curve the two differ by centimetres.
  double RearAxleOffsetM() const {
    return preview_error_m - preview_m * std::tan(heading_error_rad) -
           0.5 * curvature_per_m * preview_m * preview_m;
  }
};

struct TrailerEstimate {
  double gap_m = 0.0;      // lidar to the preceding trailer's rear face
  double lateral_m = 0.0;  // of the face centre, left positive
  // No closing rate: the gap controller differentiates the gap itself (the paper's PD), so a
  // second estimate of the same rate would be one nobody reads.
  double confidence = 1.0;
  TimePoint stamp{};
};

// One lidar scan's verdict, sent for every scan so that silence means a lost lidar: what is
// ahead in the truck's lane (a follower: its predecessor's trailer; the leader: whatever is in
// its path), or nothing.
struct LidarReport {
  TimePoint stamp{};
  std::optional<TrailerEstimate> ahead;
};

// Camera health's verdict on the latest frame.
struct CameraReport {
  TimePoint stamp{};
  bool healthy = true;
};

// What each truck publishes on V2V (paper: the saturated reference speed goes to the follower).
struct PlatoonState {
  std::uint32_t truck_id = 0;
  std::uint32_t sequence = 0;
  TimePoint stamp{};
  Mode mode = Mode::kNormal;
  std::uint32_t faults = kFaultNone;  // every fault active now
  std::uint32_t cause = kFaultNone;   // the faults behind the mode (latched until it ends)
  double speed_mps = 0.0;
  double reference_mps = 0.0;  // v̄_r,i
  double gap_m = 0.0;          // to the predecessor; 0 for the leader
  // The gap it keeps now: the target, widened while V2V is lost, rate-limited in changes.
  double gap_reference_m = 0.0;
  // The truck's estimated offset from its lane centre at the rear axle, left positive
  // (LaneEstimate::RearAxleOffsetM): none while it has no fresh lane estimate.
  std::optional<double> lane_offset_m;
  // The lane-keeping law's error e = e_L - L·tan θ (paper eq. 10), which it steers on: a mix of
  // the preview offset and the heading, not an offset. None while lane keeping does not steer.
  std::optional<double> lane_keeping_error_m;
  // The centre's targets relayed down the platoon (LV -> FV1 -> FV2, as in the paper).
  double target_speed_mps = 0.0;
  double target_gap_m = 0.0;
  // The curvature this truck drives (left positive): from its lane estimate, else its
  // steering. A follower on its lidar alone corrects for this trailer's off-tracking with it.
  double path_curvature_per_m = 0.0;
  // This truck asks the whole platoon to stop, for a cause of its own (never relayed).
  bool stop_platoon = false;
};

struct CenterCommand {
  std::uint32_t sequence = 0;
  TimePoint stamp{};
  double target_speed_mps = 0.0;
  double target_gap_m = 1.2;
  bool emergency_stop = false;
  bool clear_emergency_stop = false;
};

}  // namespace cyclops

#include "cyclops/control/supervisor/supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::control {
namespace {

constexpr std::uint32_t kCameraFaults = kFaultCameraUnhealthy | kFaultLaneLost;
// Causes that come from elsewhere: every truck hears them itself, so none relays them.
constexpr std::uint32_t kForeignCauses = kFaultPlatoonStop | kFaultEmergencyStop;
// A follower's V2V, lost or lossy: it drives on, on a wider gap.
constexpr std::uint32_t kV2vFaults = kFaultPredecessorLost | kFaultV2vLossy | kFaultV2vLate;

}  // namespace

std::uint32_t Supervisor::Faults(const SupervisorInputs& in, bool moving, double dt_s) {
  std::uint32_t f = kFaultNone;
  if (!in.link_connected) {
    f |= kFaultFirmwareLink;
  }
  if (!in.camera_healthy) {
    f |= kFaultCameraUnhealthy;
  }
  if (!in.lane_fresh) {
    f |= kFaultLaneLost;
  }
  if (!in.lidar_fresh) {
    f |= kFaultLidarLost;
  }
  if (in.center_emergency_stop || in.predecessor_emergency) {
    f |= kFaultEmergencyStop;
  }
  if (in.platoon_stop_requested) {
    f |= kFaultPlatoonStop;
  }
  if (in.shutdown) {
    f |= kFaultShutdown;
  }
  if (in.leader) {
    if (!in.center_fresh) {
      f |= kFaultCenterLost;
    }
    if (in.obstacle_brake) {
      f |= kFaultObstacle;
    }
  } else {
    if (!in.trailer_fresh) {
      f |= kFaultTrailerLost;
    }
    if (!in.predecessor_fresh) {
      f |= kFaultPredecessorLost;
    } else {
      // A lost link is not also a lossy or a late one.
      f |= in.predecessor_lossy ? kFaultV2vLossy : kFaultNone;
      f |= in.predecessor_late || in.predecessor_stale ? kFaultV2vLate : kFaultNone;
    }
  }

  // Speed consistency, judged only while the truck drives under its own command: a stop's
  // deceleration is the firmware's and the plant's, not a fault.
  const bool driving = !stopping_ && emergency_latch_ == kFaultNone && in.link_connected &&
                       (moving || in.commanded_mps > params_.standstill_mps);
  const double tolerance =
      std::max(params_.speed_mismatch_mps, params_.speed_mismatch_fraction * in.commanded_mps);
  if (driving && std::fabs(in.speed_mps - in.commanded_mps) > tolerance) {
    mismatch_s_ += dt_s;
  } else {
    mismatch_s_ = 0.0;
  }
  if (mismatch_s_ >= params_.speed_mismatch_s) {
    f |= kFaultSpeedMismatch;
  }
  return f;
}

SupervisorDecision Supervisor::Step(const SupervisorInputs& in, double t_s, double dt_s) {
  const bool moving = in.speed_mps > params_.standstill_mps;
  const std::uint32_t faults = Faults(in, moving, dt_s);
  const std::uint32_t camera_lost = faults & kCameraFaults;

  // Emergency: latched until standstill with its cause gone.
  std::uint32_t emergency = faults & (kFaultEmergencyStop | kFaultObstacle);
  if (!in.leader && moving && (faults & kFaultTrailerLost) != 0) {
    emergency |= kFaultTrailerLost | (faults & kFaultLidarLost);
  }
  const bool blind = camera_lost != 0 && (in.leader || !in.trailer_fresh);
  if (moving && blind) {
    emergency |= camera_lost;
  }
  emergency_latch_ |= emergency;
  if (emergency == kFaultNone && !moving) {
    emergency_latch_ = kFaultNone;
  }

  // Camera lost on a follower that still sees its predecessor's trailer: the safety
  // controller takes over. At standstill (booting, or stopped) there is nothing to take over.
  if (!in.leader && camera_lost != 0 && in.trailer_fresh && (moving || camera_latch_)) {
    camera_latch_ = true;
    camera_cause_ |= camera_lost;
  } else if (camera_latch_ && camera_lost == 0 && !moving) {
    camera_latch_ = false;
    camera_cause_ = kFaultNone;
  }

  // Controlled stop.
  std::uint32_t stop_causes = faults & (kFaultFirmwareLink | kFaultCenterLost | kFaultPlatoonStop |
                                        kFaultSpeedMismatch | kFaultShutdown);
  if (in.leader) {
    stop_causes |= faults & (kFaultLidarLost | kCameraFaults);
  } else {
    stop_causes |= faults & kFaultTrailerLost;
    if (!camera_latch_) {
      stop_causes |= camera_lost;
    }
  }
  if (stop_causes != kFaultNone) {
    stopping_ = true;
    stop_cause_ |= stop_causes;
  } else if (stopping_ && !moving && emergency_latch_ == kFaultNone &&
             (in.leader || in.predecessor_fresh)) {
    stopping_ = false;  // at standstill, every input there
    stop_cause_ = kFaultNone;
  }

  SupervisorDecision d;
  d.faults = faults;
  d.feed_forward = !in.leader && in.predecessor_fresh && !in.predecessor_stale;
  d.gap_factor = (faults & kV2vFaults) != 0 ? params_.sensor_only_gap_factor : 1.0;
  if (emergency_latch_ != kFaultNone) {
    d.mode = Mode::kEmergencyStop;
    d.cause = emergency_latch_;
    d.stop = StopKind::kEmergency;
  } else if (camera_latch_) {
    d.mode = Mode::kDegraded;
    d.cause = camera_cause_ | stop_cause_;
    d.stop = StopKind::kControlled;
    d.stop_decel_mps2 = params_.controlled_decel_mps2;
  } else if (stopping_) {
    d.mode = Mode::kSafeStop;
    d.cause = stop_cause_;
    d.stop = StopKind::kControlled;
    d.stop_decel_mps2 = params_.controlled_decel_mps2;
  } else if ((faults & kV2vFaults) != 0) {
    d.mode = Mode::kDegraded;
    d.cause = faults & kV2vFaults;
    d.stop = StopKind::kNone;
  } else {
    d.mode = Mode::kNormal;
    d.stop = StopKind::kNone;
  }

  if (camera_lost == 0) {
    d.lateral = LateralSource::kLaneKeeping;
  } else if (!in.leader && in.trailer_fresh) {
    d.lateral = LateralSource::kTrailerFollow;
  } else {
    d.lateral = LateralSource::kLastPath;
  }

  // Only its own causes: the V2V-degraded follower drives on and asks nothing. While it moves,
  // every cause it stops for asks, until it stands; once it stands, only the causes it still
  // has. Otherwise two trucks, each held stopped by the other's request, would hold each other
  // for good: trucks that boot at different times do exactly that (each boots without its
  // firmware link and asks the platoon to stop, and each then hears the other's request).
  const std::uint32_t own_now =
      (emergency | stop_causes | (camera_latch_ ? camera_lost : kFaultNone)) & ~kForeignCauses;
  const std::uint32_t own = moving ? d.cause & ~kForeignCauses : own_now;
  d.request_platoon_stop = d.stop != StopKind::kNone && own != kFaultNone;

  if (d.mode != mode_) {
    d.transition = ModeTransition{t_s, mode_, d.mode, d.cause};
    mode_ = d.mode;
  }
  return d;
}

}  // namespace cyclops::control

namespace cyclops::control {
namespace {

const ParamSpec<SupervisorParams> kSupervisorParamsRows[] = {
    {"standstill_mps", [](SupervisorParams& p) -> double& { return p.standstill_mps; }, "m/s", 0.0,
     1.0, "slower is standing still"},
    {"controlled_decel_mps2",
     [](SupervisorParams& p) -> double& { return p.controlled_decel_mps2; }, "m/s^2", 0.0, 10.0,
     "SAFE_STOP and the camera-lost stop decelerate this hard", 1.0, ParamBounds::kOpenMin},
    {"sensor_only_gap_factor",
     [](SupervisorParams& p) -> double& { return p.sensor_only_gap_factor; }, "", 1.0, 10.0,
     "the gap widens by this with V2V lost or lossy"},
    {"speed_mismatch_mps", [](SupervisorParams& p) -> double& { return p.speed_mismatch_mps; },
     "m/s", 0.0, 10.0, "measured against commanded speed: a mismatch beyond this"},
    {"speed_mismatch_fraction",
     [](SupervisorParams& p) -> double& { return p.speed_mismatch_fraction; }, "", 0.0, 1.0,
     "... or this fraction of the command, if larger"},
    {"speed_mismatch_s", [](SupervisorParams& p) -> double& { return p.speed_mismatch_s; }, "s",
     0.0, 60.0, "... for this long is a fault", 1.0, ParamBounds::kOpenMin},
};

const ParamTable<SupervisorParams> kSupervisorParamsTable{"supervisor", kSupervisorParamsRows};

}  // namespace

const ParamTable<SupervisorParams>& SupervisorParamTable() {
  return kSupervisorParamsTable;
}

}  // namespace cyclops::control

#pragma once

// What a run produces: a time series per truck (the CSV's rows) and the run's metrics (the
// JSON summary), filled by the runner and written by the report.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cyclops/interfaces/messages.hpp"

namespace cyclops::sim {

struct Sample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double trailer_heading_rad = 0.0;
  double speed_mps = 0.0;                // the plant's (true) speed
  double speed_ref_mps = 0.0;            // the stack's reference to the firmware
  double gap_m = 0.0;                    // true lidar-to-trailer gap; NaN for the leader
  double gap_ref_m = 0.0;                // the stack's gap reference; NaN for the leader
  double lateral_error_m = 0.0;          // rear axle from the lane centre, left positive
  double trailer_lateral_error_m = 0.0;  // trailer axle from the lane centre
  // The truck's own estimate of lateral_error_m (PlatoonState::lane_offset_m); NaN: none.
  double lane_offset_estimate_m = 0.0;
  double steer_cmd_rad = 0.0;  // the stack's command
  double steer_rad = 0.0;      // the servo's angle
  Mode mode = Mode::kNormal;
  std::uint32_t faults = 0;
  bool in_curve = false;
};

struct ModeChange {
  double t_s = 0.0;
  Mode from = Mode::kNormal;
  Mode to = Mode::kNormal;
  std::uint32_t cause = 0;  // the faults behind the new mode
};

// With perception on the sensors: how a truck's estimates compare with the truth.
struct PerceptionMetrics {
  std::uint64_t frames = 0;       // camera frames processed
  std::uint64_t lane_valid = 0;   // frames that gave a lane estimate
  double lane_error_rms_m = 0.0;  // preview error, estimate minus truth, over valid frames
  double heading_error_rms_rad = 0.0;
  std::uint64_t scans = 0;
  std::uint64_t scans_rejected = 0;        // malformed, refused by the tracker
  std::uint64_t trailer_measured = 0;      // scans that measured the predecessor's trailer
  double gap_error_rms_m = 0.0;            // estimate minus truth, over measured scans
  std::vector<double> camera_unhealthy_s;  // times camera health raised a fault
};

struct TruckMetrics {
  std::string name;
  std::uint32_t id = 0;
  double lateral_error_rms_m = 0.0;
  double lateral_error_max_m = 0.0;
  double gap_error_rms_m = 0.0;  // followers only
  double gap_error_max_m = 0.0;
  double manoeuvre_gap_error_max_m = 0.0;  // while the leader's targets change, and after
  double min_gap_m = 0.0;
  // Followers: the smallest true gap as a fraction of the gap the truck meant to keep then (its
  // stack's reference; a crashed stack's last one); 0 for the leader.
  double min_gap_fraction = 0.0;
  double speed_max_mps = 0.0;
  double decel_max_mps2 = 0.0;            // the hardest braking, from the true speed
  std::vector<double> lane_departures_s;  // times a tractor wheel crossed the lane edge
  std::vector<double> collisions_s;       // times its body started touching another's
  std::vector<ModeChange> mode_changes;
  // Where the run left the truck: its true speed, and its tractor's farthest axle centre from
  // the lane's centre line, as a fraction of the room a wheel has before it crosses the lane's
  // edge (above 1: departed).
  double final_speed_mps = 0.0;
  double final_lane_use = 0.0;
  std::optional<PerceptionMetrics> perception;  // with perception on the sensors
};

// Where and when a fault or obstacle began.
struct FaultOnset {
  std::string kind;   // a fault kind's name (scenario.hpp), or "obstacle"
  std::string truck;  // the faulted truck; an obstacle's: the leader, which meets it first
  double t_s = 0.0;
  double s_m = 0.0;  // along the road, wrapped to the lap: the faulted truck's rear axle, or
                     // the obstacle's centre
  double x_m = 0.0;
  double y_m = 0.0;
};

// A camera frame kept for the report (8-bit grey, row-major).
struct CameraSnapshot {
  std::string truck;
  double t_s = 0.0;
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> pixels;
};

// What a run gave its viewer (RunOptions::viewer) on one channel.
struct ViewerChannelCount {
  std::string topic;
  std::string schema_name;
  std::string schema_encoding;
  std::string message_encoding;
  std::uint64_t messages = 0;
};

struct ViewerRecord {
  std::vector<ViewerChannelCount> channels;
  std::int64_t start_ns = 0;  // the first and last log time
  std::int64_t end_ns = 0;
};

struct RunRecord {
  std::string scenario;
  std::uint64_t seed = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  // When every truck was first in NORMAL; tracking errors count from then. NaN: never.
  double startup_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<TruckMetrics> trucks;
  std::vector<std::vector<Sample>> samples;  // per truck
  // String stability: each follower's peak |gap error| over its predecessor's, FV2/FV1
  // onwards, while the leader's targets change and for kManoeuvreSettleS after (what the
  // leader's manoeuvres do down the platoon); over the whole run if the targets never change.
  std::vector<double> string_stability_ratios;
  // The same over the whole run, curve entries and exits included (each follower's own
  // geometry there: the straight-line gap to a trailer off-tracking round a curve).
  std::vector<double> peak_gap_error_ratios;
  // Arc-length intervals of the leader's lane that are curves, and the times the leader was
  // in one (the paper's shaded segments).
  std::vector<std::pair<double, double>> leader_curve_intervals_s;
  std::vector<CameraSnapshot> snapshots;
  std::vector<FaultOnset> onsets;
  std::uint64_t camera_frames = 0;
  std::uint64_t v2v_sent = 0;
  std::uint64_t v2v_lost = 0;
  std::optional<ViewerRecord> viewer;  // with a viewer

  double real_time_factor() const { return wall_time_s > 0.0 ? sim_time_s / wall_time_s : 0.0; }
};

}  // namespace cyclops::sim

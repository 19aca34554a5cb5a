#pragma once

// What the lidar tracker takes and gives. Two frames: the sensor frame (beam angles as the
// scanner reports them, counter-clockwise from the sensor's forward) and the truck frame (x
// forward along the truck's axis, y left, origin on the centre line where the path curvature
// is referred to, e.g. the rear axle). LidarTrackerParams' mounting yaw and offset relate them.

#include <cstdint>
#include <span>

#include "cyclops/common/geometry.hpp"

namespace cyclops::perception {

// One scan as a driver, a log or the simulator delivers it. Borrowed for the call, not kept.
struct ScanView {
  double stamp_s = 0.0;              // the tracker's clock; must not go backwards
  double angle_min_rad = 0.0;        // beam 0, sensor frame
  double angle_increment_rad = 0.0;  // between beams; negative for a clockwise sweep
  std::span<const float> ranges_m;   // NaN, inf or outside [min, max]: no return
  double min_range_m = 0.0;
  double max_range_m = 0.0;
};

// A return kept for segmentation, in the truck frame.
struct ScanPoint {
  Vec2 position;
  double range_m = 0.0;
  int beam = 0;   // index into ScanView::ranges_m
  int order = 0;  // position in the angular walk: beams apart = order difference
};

// A straight piece of surface fitted to consecutive points (total least squares).
struct LineSegment {
  Vec2 first;   // ends on the fitted line, in angular order; free edges extended by half a
  Vec2 last;    // beam spacing so the length is not one spacing short on average
  Vec2 centre;  // midpoint of the ends
  Vec2 normal;  // unit, pointing to the lidar's side of the line
  double length_m = 0.0;
  double rms_m = 0.0;   // orthogonal residual
  int first_point = 0;  // [first_point, end_point) into the points of the scan
  int end_point = 0;
  int first_group = 0;  // breakpoint groups it spans (merging may join two)
  int last_group = 0;
  bool first_free = false;  // the end is a group boundary (an edge), not a split (a corner)
  bool last_free = false;

  int points() const { return end_point - first_point; }
};

// One object: consecutive segments from joined groups (a trailer's rear face plus, in a curve,
// its side face).
struct Cluster {
  int first_segment = 0;  // [first_segment, end_segment) into the segments of the scan
  int end_segment = 0;
  int face_segment = 0;        // the face whose normal points back along the truck's axis
  Vec2 face_centre;            // truck frame
  double path_offset_m = 0.0;  // face centre from the own path, left positive
  bool in_gate = false;        // inside the lane gate
  std::uint32_t track_id = 0;  // the track it fed this scan, 0 if none
};

// Why the tracker has no target.
enum class TargetState : std::uint8_t {
  kSearching,  // nothing followed yet
  kTracking,   // the target was measured in this scan
  kCoasting,   // not seen in this scan, predicted; age_s says for how long
  kLost,       // the followed target is gone; `loss` says why
};

enum class TargetLoss : std::uint8_t {
  kNone,
  kTimeout,   // not measured for longer than track_timeout_s
  kLeftGate,  // still tracked, but outside the lane gate or the gap range
};

const char* ToString(TargetState state);
const char* ToString(TargetLoss loss);

// The preceding trailer (or, on the leader, the nearest obstacle in the lane). Numbers are NaN
// when !valid, so a consumer that forgets to look at `valid` cannot use a stale gap.
struct TrailerTrack {
  bool valid = false;
  double gap_m = 0.0;        // lidar to the rear face's centre, along the truck's forward axis
  double lateral_m = 0.0;    // the face centre's y in the truck frame
  double bearing_rad = 0.0;  // of the face centre from the lidar, truck axes, atan2
  double closing_mps = 0.0;  // -d(gap)/dt: positive when the gap shrinks
  double width_m = 0.0;      // visible length of the rear face in the last measurement
  double confidence = 0.0;   // 0..1: hit history, scaled down while coasting
  double age_s = 0.0;        // since the last measurement of this target (lost: of the last one)
  int points = 0;            // on the rear face in this scan (0 while coasting)
  std::uint32_t track_id = 0;
  TargetState state = TargetState::kSearching;
  TargetLoss loss = TargetLoss::kNone;
};

// A filtered object, confirmed or not.
struct TrackedObject {
  std::uint32_t id = 0;
  bool confirmed = false;
  double gap_m = 0.0;  // same axes as TrailerTrack
  double lateral_m = 0.0;
  double gap_rate_mps = 0.0;
  double lateral_rate_mps = 0.0;
  double gap_variance_m2 = 0.0;
  double born_s = 0.0;
  double last_seen_s = 0.0;
  int hits = 0;
  int misses = 0;        // consecutive
  double quality = 0.0;  // moving average of hit (1) / miss (0)
  double width_m = 0.0;
  int points = 0;  // in this scan
  double path_offset_m = 0.0;
  bool in_gate = false;
};

// Totals since construction or Reset().
struct LidarTrackerCounters {
  std::uint64_t scans = 0;
  std::uint64_t scans_rejected = 0;  // malformed scans (Update returned an error)
  std::uint64_t points_used = 0;     // returns inside the sector that reached segmentation
  std::uint64_t points_dropped = 0;  // in groups smaller than min_group_points
  std::uint64_t segments = 0;
  std::uint64_t clusters = 0;
  std::uint64_t tracks_born = 0;
  std::uint64_t tracks_confirmed = 0;
  std::uint64_t tracks_dropped = 0;
  std::uint64_t target_switches = 0;  // followed target changed without a loss in between
  std::uint64_t target_losses = 0;
  std::uint64_t reacquisitions = 0;  // the followed target matched beyond the association gate
};

}  // namespace cyclops::perception

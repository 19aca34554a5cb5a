#pragma once

// The preceding trailer from a single-plane lidar (issue 8 item 2). Per scan:
//   1. segmentation (scan_segmenter.hpp): objects, each with the face that looks back at us;
//   2. the face's centre is the object's measurement: gap = its x from the lidar along the
//      truck's axis (the fitted rear face at its centre, not a circle's centre minus radius,
//      which reads 5 cm short for a 0.174 m face), lateral = its y;
//   3. constant-velocity Kalman tracks on (gap, lateral), matched by gated nearest distance,
//      confirmed after birth_hits, dropped after track_timeout_s without a measurement;
//   4. the target: the nearest confirmed track inside the lane gate (the own path bent by
//      the curvature given with the scan). Not seen: predicted, with age_s and falling
//      confidence, until the timeout; then invalid, with the reason, never a held value.
//
//   LidarTracker tracker(params);
//   Result<TrailerTrack> trailer = tracker.Update(scan, path_curvature_per_m);
//   if (trailer.ok() && trailer->valid) { ... trailer->gap_m ... }

#include <cstdint>
#include <span>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/perception/lidar_params.hpp"
#include "cyclops/perception/lidar_types.hpp"
#include "cyclops/perception/scan_segmenter.hpp"
#include "cyclops/perception/track_filter.hpp"

namespace cyclops::perception {

class LidarTracker {
 public:
  // `params` should pass Validate (ParseLidarTrackerParams checks it); counts, angles and
  // timeouts that would break the loop are clamped to usable values, nothing else is fixed.
  explicit LidarTracker(const LidarTrackerParams& params = {});

  // One scan; `path_curvature_per_m` bends the lane gate (left positive, 0 = straight).
  // Errors: a malformed scan or a stamp older than the last one; the tracks are then kept as
  // they were and the next good scan carries on.
  Result<TrailerTrack> Update(const ScanView& scan, double path_curvature_per_m = 0.0);

  // Forgets all tracks and the target (counters too).
  void Reset();

  const TrailerTrack& target() const { return target_; }
  const LidarTrackerParams& params() const { return params_; }
  const LidarTrackerCounters& counters() const { return counters_; }

  // The last accepted scan's intermediate results, for overlays and tests.
  std::span<const ScanPoint> points() const { return segmenter_.points(); }
  std::span<const LineSegment> segments() const { return segmenter_.segments(); }
  std::span<const Cluster> clusters() const { return segmenter_.clusters(); }
  std::span<const TrackedObject> tracks() const { return published_; }

 private:
  struct Track {
    TrackedObject info;
    ConstantVelocityFilter gap;
    ConstantVelocityFilter lateral;
    double state_time_s = 0.0;
  };
  struct Observation {
    double gap_m;
    double lateral_m;
    double gap_variance_m2;
    double width_m;
    int points;
    int cluster;
  };
  struct Pair {
    double distance_m;
    int track;
    int observation;
  };

  void Observe();
  void PredictTracks(double stamp_s);
  void Associate(double path_curvature_per_m);
  void UpdateTracks(double stamp_s, double path_curvature_per_m);
  void SelectTarget(double stamp_s);
  void Publish();
  bool InGate(double gap_m, double lateral_m, double path_curvature_per_m,
              double* path_offset_m) const;

  LidarTrackerParams params_;
  ScanSegmenter segmenter_;
  LidarTrackerCounters counters_;

  std::vector<Track> tracks_;
  std::vector<TrackedObject> published_;
  std::vector<Observation> observations_;
  std::vector<Pair> pairs_;
  std::vector<int> track_match_;        // observation per track, -1 if none
  std::vector<int> observation_match_;  // track per observation, -1 if none
  int reacquired_track_ = -1;           // the followed track, matched beyond the gate

  bool started_ = false;
  double last_stamp_s_ = 0.0;
  std::uint32_t next_id_ = 1;
  std::uint32_t followed_id_ = 0;  // 0: none
  double followed_seen_s_ = 0.0;   // when the followed (or last lost) target was measured
  bool had_target_ = false;
  TargetLoss last_loss_ = TargetLoss::kNone;
  TrailerTrack target_;
};

}  // namespace cyclops::perception

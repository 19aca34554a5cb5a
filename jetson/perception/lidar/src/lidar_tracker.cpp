#include "cyclops/perception/lidar_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "cyclops/perception/lane_gate.hpp"

namespace cyclops::perception {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Weight of the newest hit or miss in a track's quality: about the last five scans count.
constexpr double kQualityWeight = 0.3;
// A new track's speed is unknown: one sigma of 1 m/s covers any 1/14 truck.
constexpr double kBirthRateVariance = 1.0;

// The constructor's contract is a validated set; this only keeps a bad one from crashing.
LidarTrackerParams Usable(LidarTrackerParams p) {
  p.sector_half_angle_rad = std::clamp(p.sector_half_angle_rad, 1e-3, std::numbers::pi);
  p.breakpoint_incidence_rad = std::clamp(p.breakpoint_incidence_rad, 1e-3, 0.5 * std::numbers::pi);
  p.min_group_points = std::max(p.min_group_points, 2);
  p.birth_hits = std::max(p.birth_hits, 1);
  p.tentative_max_misses = std::max(p.tentative_max_misses, 0);
  p.max_tracks = std::max(p.max_tracks, 1);
  p.max_beam_gap = std::max(p.max_beam_gap, 0);
  p.track_timeout_s = std::max(p.track_timeout_s, 1e-3);
  p.gap_sigma_floor_m = std::max(p.gap_sigma_floor_m, 1e-6);
  p.lateral_sigma_m = std::max(p.lateral_sigma_m, 1e-6);
  return p;
}

}  // namespace

const char* ToString(TargetState state) {
  switch (state) {
    case TargetState::kSearching:
      return "searching";
    case TargetState::kTracking:
      return "tracking";
    case TargetState::kCoasting:
      return "coasting";
    case TargetState::kLost:
      return "lost";
  }
  return "?";
}

const char* ToString(TargetLoss loss) {
  switch (loss) {
    case TargetLoss::kNone:
      return "none";
    case TargetLoss::kTimeout:
      return "timeout";
    case TargetLoss::kLeftGate:
      return "left the lane gate";
  }
  return "?";
}

LidarTracker::LidarTracker(const LidarTrackerParams& params)
    : params_(Usable(params)), segmenter_(params_) {
  const auto capacity = static_cast<std::size_t>(params_.max_tracks);
  tracks_.reserve(capacity);
  published_.reserve(capacity);
  track_match_.reserve(capacity);
  Reset();
}

void LidarTracker::Reset() {
  tracks_.clear();
  published_.clear();
  counters_ = {};
  started_ = false;
  last_stamp_s_ = 0.0;
  next_id_ = 1;
  followed_id_ = 0;
  followed_seen_s_ = 0.0;
  had_target_ = false;
  last_loss_ = TargetLoss::kNone;
  target_ = {};
  target_.gap_m = target_.lateral_m = target_.bearing_rad = target_.closing_mps = target_.width_m =
      kNaN;
  target_.age_s = std::numeric_limits<double>::infinity();
}

bool LidarTracker::InGate(double gap_m, double lateral_m, double path_curvature_per_m,
                          double* path_offset_m) const {
  // The path starts at the truck-frame origin; the gap is measured from the lidar.
  *path_offset_m = PathOffset(gap_m + params_.mount_offset.x_m, lateral_m, path_curvature_per_m);
  if (gap_m < params_.min_gap_m || gap_m > params_.max_gap_m) {
    return false;
  }
  return !params_.lane_gate || std::fabs(*path_offset_m) <= params_.lane_half_width_m;
}

void LidarTracker::Observe() {
  observations_.clear();
  const std::span<const LineSegment> segments = segmenter_.segments();
  const std::span<const Cluster> clusters = segmenter_.clusters();
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const LineSegment& face = segments[static_cast<std::size_t>(clusters[i].face_segment)];
    const double n = static_cast<double>(face.points());
    // The face line's offset is known to rms/sqrt(n); the floor stands for what the fit cannot
    // see (mixed pixels, the scan's skew while the gap changes).
    const double gap_variance = std::max(params_.gap_sigma_floor_m * params_.gap_sigma_floor_m,
                                         face.rms_m * face.rms_m / n);
    observations_.push_back({face.centre.x_m - params_.mount_offset.x_m, face.centre.y_m,
                             gap_variance, face.length_m, face.points(), static_cast<int>(i)});
  }
}

void LidarTracker::PredictTracks(double stamp_s) {
  for (Track& t : tracks_) {
    const double dt_s = stamp_s - t.state_time_s;
    t.gap.Predict(dt_s, params_.accel_noise_mps2);
    t.lateral.Predict(dt_s, params_.accel_noise_mps2);
    t.state_time_s = stamp_s;
    t.info.points = 0;
  }
}

void LidarTracker::Associate(double path_curvature_per_m) {
  pairs_.clear();
  reacquired_track_ = -1;
  track_match_.assign(tracks_.size(), -1);
  observation_match_.assign(observations_.size(), -1);
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    for (std::size_t o = 0; o < observations_.size(); ++o) {
      const double distance_m =
          std::hypot(observations_[o].gap_m - tracks_[t].gap.position(),
                     observations_[o].lateral_m - tracks_[t].lateral.position());
      if (distance_m <= params_.association_gate_m) {
        pairs_.push_back({distance_m, static_cast<int>(t), static_cast<int>(o)});
      }
    }
  }
  // Greedy on the globally sorted distances: with objects tens of centimetres apart and a
  // gate of a few, it gives the optimal assignment in practice without a Hungarian solver.
  std::sort(pairs_.begin(), pairs_.end(),
            [](const Pair& a, const Pair& b) { return a.distance_m < b.distance_m; });
  for (const Pair& p : pairs_) {
    const auto t = static_cast<std::size_t>(p.track);
    const auto o = static_cast<std::size_t>(p.observation);
    if (track_match_[t] < 0 && observation_match_[o] < 0) {
      track_match_[t] = p.observation;
      observation_match_[o] = p.track;
    }
  }
  // A second chance for the followed track alone, within the wider gate.
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    if (tracks_[t].info.id != followed_id_ || track_match_[t] >= 0) {
      continue;
    }
    int best = -1;
    double best_m = params_.reacquire_gate_m;
    for (std::size_t o = 0; o < observations_.size(); ++o) {
      const Observation& obs = observations_[o];
      double offset_m = 0.0;
      InGate(obs.gap_m, obs.lateral_m, path_curvature_per_m, &offset_m);
      const double distance_m = std::hypot(obs.gap_m - tracks_[t].gap.position(),
                                           obs.lateral_m - tracks_[t].lateral.position());
      if (observation_match_[o] < 0 && distance_m <= best_m &&
          (!params_.lane_gate || std::fabs(offset_m) <= params_.keep_half_width_m)) {
        best = static_cast<int>(o);
        best_m = distance_m;
      }
    }
    if (best >= 0) {
      track_match_[t] = best;
      observation_match_[static_cast<std::size_t>(best)] = static_cast<int>(t);
      reacquired_track_ = static_cast<int>(t);
      ++counters_.reacquisitions;
    }
  }
}

void LidarTracker::UpdateTracks(double stamp_s, double path_curvature_per_m) {
  const std::span<Cluster> clusters = segmenter_.mutable_clusters();
  const double lateral_variance = params_.lateral_sigma_m * params_.lateral_sigma_m;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& track = tracks_[t];
    TrackedObject& info = track.info;
    if (track_match_[t] >= 0) {
      const Observation& o = observations_[static_cast<std::size_t>(track_match_[t])];
      if (static_cast<int>(t) == reacquired_track_) {
        track.gap.Restart(o.gap_m, o.gap_variance_m2);
        track.lateral.Restart(o.lateral_m, lateral_variance);
      } else {
        track.gap.Correct(o.gap_m, o.gap_variance_m2);
        track.lateral.Correct(o.lateral_m, lateral_variance);
      }
      ++info.hits;
      info.misses = 0;
      info.last_seen_s = stamp_s;
      info.quality += kQualityWeight * (1.0 - info.quality);
      info.width_m = o.width_m;
      info.points = o.points;
      clusters[static_cast<std::size_t>(o.cluster)].track_id = info.id;
      if (!info.confirmed && info.hits >= params_.birth_hits) {
        info.confirmed = true;
        ++counters_.tracks_confirmed;
      }
    } else {
      ++info.misses;
      info.quality -= kQualityWeight * info.quality;
    }
  }
  const auto dead = [&](const Track& track) {
    const TrackedObject& info = track.info;
    // The slack absorbs the rounding of stamps: 0.7 - 0.4 may exceed 0.3.
    return info.confirmed ? stamp_s - info.last_seen_s > params_.track_timeout_s + 1e-9
                          : info.misses > params_.tentative_max_misses;
  };
  const auto removed = std::remove_if(tracks_.begin(), tracks_.end(), dead);
  counters_.tracks_dropped += static_cast<std::uint64_t>(tracks_.end() - removed);
  tracks_.erase(removed, tracks_.end());

  for (std::size_t o = 0; o < observations_.size(); ++o) {
    if (observation_match_[o] >= 0 ||
        tracks_.size() >= static_cast<std::size_t>(params_.max_tracks)) {
      continue;
    }
    const Observation& obs = observations_[o];
    Track track;
    track.gap.Reset(obs.gap_m, obs.gap_variance_m2, kBirthRateVariance);
    track.lateral.Reset(obs.lateral_m, lateral_variance, kBirthRateVariance);
    track.state_time_s = stamp_s;
    TrackedObject& info = track.info;
    info.id = next_id_++;
    info.born_s = stamp_s;
    info.last_seen_s = stamp_s;
    info.hits = 1;
    info.quality = kQualityWeight;
    info.width_m = obs.width_m;
    info.points = obs.points;
    info.confirmed = params_.birth_hits <= 1;
    counters_.tracks_confirmed += info.confirmed ? 1U : 0U;
    clusters[static_cast<std::size_t>(obs.cluster)].track_id = info.id;
    tracks_.push_back(track);
    ++counters_.tracks_born;
  }

  for (Track& track : tracks_) {
    TrackedObject& info = track.info;
    info.gap_m = track.gap.position();
    info.lateral_m = track.lateral.position();
    info.gap_rate_mps = track.gap.rate();
    info.lateral_rate_mps = track.lateral.rate();
    info.gap_variance_m2 = track.gap.position_variance();
    info.in_gate = InGate(info.gap_m, info.lateral_m, path_curvature_per_m, &info.path_offset_m);
  }
  for (Cluster& c : clusters) {
    const double gap_m = c.face_centre.x_m - params_.mount_offset.x_m;
    c.in_gate = InGate(gap_m, c.face_centre.y_m, path_curvature_per_m, &c.path_offset_m);
  }
}

void LidarTracker::SelectTarget(double stamp_s) {
  // The nearest confirmed track in the gate, or the followed one while it stays within the
  // wider keep gate: nearer objects (a cut-in) still win, farther ones never replace it.
  const Track* best = nullptr;
  bool followed_alive = false;
  for (const Track& t : tracks_) {
    const bool followed = t.info.id == followed_id_;
    followed_alive = followed_alive || followed;
    const bool kept = followed && t.info.gap_m >= params_.min_gap_m &&
                      t.info.gap_m <= params_.max_gap_m &&
                      std::fabs(t.info.path_offset_m) <= params_.keep_half_width_m;
    if (t.info.confirmed && (t.info.in_gate || kept) &&
        (best == nullptr || t.info.gap_m < best->info.gap_m)) {
      best = &t;
    }
  }
  TrailerTrack out;
  if (best != nullptr) {
    const TrackedObject& info = best->info;
    if (followed_id_ != 0 && followed_id_ != info.id) {
      ++counters_.target_switches;
    }
    followed_id_ = info.id;
    followed_seen_s_ = info.last_seen_s;
    had_target_ = true;
    last_loss_ = TargetLoss::kNone;
    out.valid = true;
    out.gap_m = info.gap_m;
    out.lateral_m = info.lateral_m;
    // atan2 from the lidar: atan(y/x) of the original folds a target behind onto one ahead.
    out.bearing_rad = std::atan2(info.lateral_m - params_.mount_offset.y_m, info.gap_m);
    out.closing_mps = -info.gap_rate_mps;
    out.width_m = info.width_m;
    out.age_s = stamp_s - info.last_seen_s;
    out.confidence =
        std::clamp(info.quality * (1.0 - out.age_s / params_.track_timeout_s), 0.0, 1.0);
    out.points = info.points;
    out.track_id = info.id;
    out.state = out.age_s > 0.0 ? TargetState::kCoasting : TargetState::kTracking;
    out.loss = TargetLoss::kNone;
    target_ = out;
    return;
  }
  if (followed_id_ != 0) {
    last_loss_ = followed_alive ? TargetLoss::kLeftGate : TargetLoss::kTimeout;
    ++counters_.target_losses;
    out.track_id = followed_id_;
    followed_id_ = 0;
  } else {
    out.track_id = target_.track_id;
  }
  out.valid = false;
  out.gap_m = out.lateral_m = out.bearing_rad = out.closing_mps = out.width_m = kNaN;
  out.confidence = 0.0;
  out.points = 0;
  out.age_s = had_target_ ? stamp_s - followed_seen_s_ : std::numeric_limits<double>::infinity();
  out.state = had_target_ ? TargetState::kLost : TargetState::kSearching;
  out.loss = last_loss_;
  target_ = out;
}

void LidarTracker::Publish() {
  published_.clear();
  for (const Track& t : tracks_) {
    published_.push_back(t.info);
  }
}

Result<TrailerTrack> LidarTracker::Update(const ScanView& scan, double path_curvature_per_m) {
  if (!std::isfinite(scan.stamp_s) || (started_ && scan.stamp_s < last_stamp_s_)) {
    ++counters_.scans_rejected;
    return Status(StatusCode::kInvalidArgument,
                  "lidar scan: stamp " + std::to_string(scan.stamp_s) +
                      " s is not finite or older than the last scan's " +
                      std::to_string(last_stamp_s_) + " s");
  }
  if (!std::isfinite(path_curvature_per_m)) {
    ++counters_.scans_rejected;
    return Status(StatusCode::kInvalidArgument, "lidar scan: path curvature is not finite");
  }
  if (Status status = segmenter_.Segment(scan); !status.ok()) {
    ++counters_.scans_rejected;
    return status;
  }
  started_ = true;
  last_stamp_s_ = scan.stamp_s;
  ++counters_.scans;
  counters_.points_used += segmenter_.points().size();
  counters_.points_dropped += segmenter_.dropped_points();
  counters_.segments += segmenter_.segments().size();
  counters_.clusters += segmenter_.clusters().size();

  Observe();
  PredictTracks(scan.stamp_s);
  Associate(path_curvature_per_m);
  UpdateTracks(scan.stamp_s, path_curvature_per_m);
  SelectTarget(scan.stamp_s);
  Publish();
  return target_;
}

}  // namespace cyclops::perception

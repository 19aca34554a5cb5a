#include "cyclops/perception/scan_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "cyclops/perception/line_fit.hpp"

namespace cyclops::perception {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::size_t Index(int i) {
  return static_cast<std::size_t>(i);
}

// How many of a group's last points a new return may join.
constexpr int kLookBack = 3;

}  // namespace

ScanSegmenter::ScanSegmenter(const LidarTrackerParams& params) : params_(params) {}

void ScanSegmenter::PrepareBeams(const ScanView& scan) {
  const std::size_t n = scan.ranges_m.size();
  if (n == table_beams_ && scan.angle_min_rad == table_angle_min_rad_ &&
      scan.angle_increment_rad == table_increment_rad_) {
    return;
  }
  table_beams_ = n;
  table_angle_min_rad_ = scan.angle_min_rad;
  table_increment_rad_ = scan.angle_increment_rad;
  cos_.resize(n);
  sin_.resize(n);
  in_sector_.resize(n);
  first_outside_ = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double truck_angle_rad = scan.angle_min_rad +
                                   static_cast<double>(i) * scan.angle_increment_rad +
                                   params_.mount_yaw_rad;
    cos_[i] = std::cos(truck_angle_rad);
    sin_[i] = std::sin(truck_angle_rad);
    const bool inside =
        std::fabs(WrapAngle(truck_angle_rad)) <= params_.sector_half_angle_rad + 1e-12;
    in_sector_[i] = inside ? 1 : 0;
    if (!inside && first_outside_ == n) {
      first_outside_ = i;
    }
  }
  abs_increment_rad_ = std::fabs(scan.angle_increment_rad);
  // Half a beam of slack: 360 / 0.36 = 1000 beams may carry a rounded step.
  full_circle_ = static_cast<double>(n) * abs_increment_rad_ >= kTwoPi - 0.5 * abs_increment_rad_;
  const double lambda = params_.breakpoint_incidence_rad;
  adjacent_ratio_ = abs_increment_rad_ < lambda
                        ? std::sin(abs_increment_rad_) / std::sin(lambda - abs_increment_rad_)
                        : -1.0;
}

std::size_t ScanSegmenter::WalkStart(const ScanView& scan) const {
  if (!full_circle_) {
    return 0;
  }
  // On a full turn the walk must not begin inside an object, or the seam would cut it in two:
  // begin outside the sector, or, with the whole turn in the sector, at a beam with no return.
  if (first_outside_ < table_beams_) {
    return first_outside_;
  }
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = static_cast<double>(scan.ranges_m[i]);
    if (!(r >= scan.min_range_m && r <= scan.max_range_m)) {
      return i;
    }
  }
  return 0;
}

void ScanSegmenter::CloseGroup() {
  const int end = static_cast<int>(points_.size());
  const int size = end - group_start_;
  if (size > 0 && size < params_.min_group_points) {
    dropped_points_ += static_cast<std::size_t>(size);
    // Dropping here keeps points_ gap-free, so segments of neighbouring kept groups abut.
    points_.resize(Index(group_start_));
  } else if (size > 0) {
    groups_.push_back({group_start_, end});
  }
  group_start_ = static_cast<int>(points_.size());
}

void ScanSegmenter::ExtractGroups(const ScanView& scan) {
  const std::size_t n = scan.ranges_m.size();
  const std::size_t start = WalkStart(scan);
  const double lambda = params_.breakpoint_incidence_rad;
  const double noise_m = 3.0 * params_.range_sigma_m;
  group_start_ = 0;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t i = start + k;
    if (i >= n) {
      i -= n;
    }
    if (in_sector_[i] == 0) {
      continue;
    }
    const double r = static_cast<double>(scan.ranges_m[i]);
    // Written so that NaN fails; inf fails the upper bound.
    if (!(r >= scan.min_range_m && r <= scan.max_range_m)) {
      continue;
    }
    const Vec2 p = params_.mount_offset + r * Vec2{cos_[i], sin_[i]};
    const int order = static_cast<int>(k);
    const int group_size = static_cast<int>(points_.size()) - group_start_;
    if (group_size > 0) {
      // Joins if close enough to any of the group's last few points: a single return thrown
      // off by noise (1 cm against 1 mm beam spacing at 0.3 m) then does not cut a face.
      bool joined = false;
      for (int back = 1; back <= std::min(kLookBack, group_size) && !joined; ++back) {
        const ScanPoint& prev = points_[points_.size() - static_cast<std::size_t>(back)];
        const int beams_apart = order - prev.order;
        if (beams_apart > params_.max_beam_gap + 1) {
          break;  // older points are farther still
        }
        double ratio = adjacent_ratio_;
        if (beams_apart != 1) {
          const double dphi = static_cast<double>(beams_apart) * abs_increment_rad_;
          ratio = dphi < lambda ? std::sin(dphi) / std::sin(lambda - dphi) : -1.0;
        }
        if (ratio >= 0.0) {
          const double limit_m = prev.range_m * ratio + noise_m;
          const Vec2 d = p - prev.position;
          joined = d.Dot(d) <= limit_m * limit_m;
        }
      }
      if (!joined) {
        CloseGroup();
      }
    }
    points_.push_back({p, r, static_cast<int>(i), order});
  }
  CloseGroup();
}

LineSegment ScanSegmenter::MakeSegment(int first, int end, bool first_free, bool last_free,
                                       int first_group, int last_group) const {
  // A split point is the corner, shared by both faces and on neither exactly: leave it out of
  // the fits (it still bounds the ends).
  const int fit_first = first + (first_free ? 0 : 1);
  const int fit_end = end - (last_free ? 0 : 1);
  const LineFit fit = fit_end - fit_first >= 2 ? FitLine(points_, fit_first, fit_end)
                                               : FitLine(points_, first, end);
  LineSegment s;
  s.first_point = first;
  s.end_point = end;
  s.first_group = first_group;
  s.last_group = last_group;
  s.first_free = first_free;
  s.last_free = last_free;
  s.rms_m = fit.rms_m;
  s.first = fit.Project(points_[Index(first)].position);
  s.last = fit.Project(points_[Index(end - 1)].position);
  Vec2 along = s.last - s.first;
  const double length = along.Norm();
  along = length > 0.0 ? (1.0 / length) * along : fit.direction;
  if (params_.extend_free_ends && end - first >= 2) {
    if (first_free) {
      const double spacing =
          std::fabs(along.Dot(points_[Index(first + 1)].position - points_[Index(first)].position));
      s.first = s.first - (0.5 * spacing) * along;
    }
    if (last_free) {
      const double spacing =
          std::fabs(along.Dot(points_[Index(end - 1)].position - points_[Index(end - 2)].position));
      s.last = s.last + (0.5 * spacing) * along;
    }
  }
  s.centre = 0.5 * (s.first + s.last);
  s.length_m = (s.last - s.first).Norm();
  s.normal = fit.normal;
  if (s.normal.Dot(params_.mount_offset - s.centre) < 0.0) {
    s.normal = -1.0 * s.normal;
  }
  return s;
}

void ScanSegmenter::SplitGroups() {
  const int min_points = params_.min_group_points;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    stack_.clear();
    stack_.push_back({groups_[g].first, groups_[g].end, true, true, static_cast<int>(g)});
    while (!stack_.empty()) {
      const Pending part = stack_.back();
      stack_.pop_back();
      const LineFit fit = FitLine(points_, part.first, part.end);
      int farthest = part.first;
      double farthest_m = -1.0;
      for (int i = part.first; i < part.end; ++i) {
        const double d = std::fabs(fit.Distance(points_[Index(i)].position));
        if (d > farthest_m) {
          farthest_m = d;
          farthest = i;
        }
      }
      auto splittable = [&](int at) {
        return at + 1 - part.first >= min_points && part.end - at >= min_points;
      };
      int split_at = -1;
      if (farthest_m > params_.split_distance_m) {
        if (splittable(farthest)) {
          split_at = farthest;
        } else {
          // The least-squares line of an L with one long leg lies along that leg, so its
          // farthest point is the short leg's tip, not the corner; the end-point chord finds
          // the corner.
          const Vec2 a = points_[Index(part.first)].position;
          const Vec2 b = points_[Index(part.end - 1)].position;
          const Vec2 ab = b - a;
          const double ab_m = ab.Norm();
          double chord_m = -1.0;
          for (int i = part.first + 1; ab_m > 0.0 && i + 1 < part.end; ++i) {
            const double d = std::fabs(ab.Cross(points_[Index(i)].position - a)) / ab_m;
            if (d > chord_m) {
              chord_m = d;
              farthest = i;
            }
          }
          if (chord_m > params_.split_distance_m && splittable(farthest)) {
            split_at = farthest;
          } else if (chord_m > params_.split_distance_m) {
            // A leg too sparse to be a face: a side seen at grazing incidence, a return or two
            // per ten centimetres. Left in, it drags the other face's line and centre towards
            // itself (a trailer's rear face seen with its side in a curve); so it is dropped,
            // and the corner bounds the face that remains.
            const bool short_left = farthest + 1 - part.first < min_points;
            const bool short_right = part.end - farthest < min_points;
            if (short_left && !short_right) {
              stack_.push_back({farthest, part.end, false, part.last_free, part.group});
              continue;
            }
            if (short_right && !short_left) {
              stack_.push_back({part.first, farthest + 1, part.first_free, false, part.group});
              continue;
            }
          }
        }
      }
      if (split_at < 0) {
        segments_.push_back(MakeSegment(part.first, part.end, part.first_free, part.last_free,
                                        part.group, part.group));
        continue;
      }
      // The corner point belongs to both faces. Right half first: the stack is LIFO and the
      // segments must come out in angular order.
      stack_.push_back({split_at, part.end, false, part.last_free, part.group});
      stack_.push_back({part.first, split_at + 1, part.first_free, false, part.group});
    }
  }
}

bool ScanSegmenter::TryMerge(const LineSegment& a, const LineSegment& b,
                             LineSegment* merged) const {
  if ((b.first - a.last).Norm() > params_.merge_separation_m) {
    return false;
  }
  const int first = a.first_point;
  const int end = std::max(a.end_point, b.end_point);
  const LineFit fit = FitLine(points_, first, end);
  for (const Vec2 p : {a.first, a.last, b.first, b.last}) {
    if (std::fabs(fit.Distance(p)) > params_.merge_spread_m) {
      return false;
    }
  }
  // Two groups joined: the ends between them are no longer free.
  *merged = MakeSegment(first, end, a.first_free, b.last_free, a.first_group, b.last_group);
  return true;
}

void ScanSegmenter::MergeSegments() {
  // Neighbours in angular order only (obstacle_detector tries all pairs): a wall seen on both
  // sides of the trailer must not become one segment through it, and one pass is O(n).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    LineSegment merged;
    if (kept > 0 && TryMerge(segments_[kept - 1], segments_[i], &merged)) {
      segments_[kept - 1] = merged;
      continue;
    }
    segments_[kept++] = segments_[i];
  }
  segments_.resize(kept);
}

void ScanSegmenter::BuildClusters() {
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const LineSegment& s = segments_[i];
    if (clusters_.empty() || s.first_group > segments_[i - 1].last_group) {
      Cluster c;
      c.first_segment = static_cast<int>(i);
      clusters_.push_back(c);
    }
    clusters_.back().end_segment = static_cast<int>(i) + 1;
  }
  for (Cluster& c : clusters_) {
    // The face looking most directly back at the lidar: the rear face, also when the
    // trailer's side shows in a curve (ahead and yawed by psi, its rear faces us at about
    // psi - bearing, its side at 90 degrees minus that).
    double best = -2.0;
    for (int i = c.first_segment; i < c.end_segment; ++i) {
      const LineSegment& s = segments_[Index(i)];
      const Vec2 to_lidar = params_.mount_offset - s.centre;
      const double distance = to_lidar.Norm();
      const double facing = distance > 0.0 ? s.normal.Dot(to_lidar) / distance : 0.0;
      if (facing > best) {
        best = facing;
        c.face_segment = i;
      }
    }
    c.face_centre = segments_[Index(c.face_segment)].centre;
  }
}

Status ScanSegmenter::Segment(const ScanView& scan) {
  points_.clear();
  groups_.clear();
  segments_.clear();
  clusters_.clear();
  dropped_points_ = 0;
  if (scan.ranges_m.empty()) {
    return Status(StatusCode::kInvalidArgument, "lidar scan: no beams");
  }
  if (!std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) ||
      scan.angle_increment_rad == 0.0 ||
      static_cast<double>(scan.ranges_m.size()) * std::fabs(scan.angle_increment_rad) >
          kTwoPi + std::fabs(scan.angle_increment_rad)) {
    return Status(StatusCode::kInvalidArgument,
                  "lidar scan: angle_increment_rad " + std::to_string(scan.angle_increment_rad) +
                      " is zero, not finite, or sweeps more than a turn");
  }
  if (!(scan.min_range_m >= 0.0) || !(scan.max_range_m > scan.min_range_m) ||
      !std::isfinite(scan.max_range_m)) {
    return Status(StatusCode::kInvalidArgument,
                  "lidar scan: range limits [" + std::to_string(scan.min_range_m) + ", " +
                      std::to_string(scan.max_range_m) + "] are not a finite interval");
  }
  PrepareBeams(scan);
  ExtractGroups(scan);
  SplitGroups();
  MergeSegments();
  BuildClusters();
  return Status::Ok();
}

}  // namespace cyclops::perception

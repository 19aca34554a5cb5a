#pragma once

// One scan to objects: the returns inside the front sector in the truck frame (angular order
// kept, across the scan's seam for a 360-degree scanner), breakpoint groups, split-and-merge
// line segments fitted by total least squares, and clusters of segments with the face that
// looks back at the lidar. Buffers are members, reused from scan to scan.

#include <cstddef>
#include <span>
#include <vector>

#include "cyclops/common/status.hpp"
#include "cyclops/perception/lidar_params.hpp"
#include "cyclops/perception/lidar_types.hpp"

namespace cyclops::perception {

class ScanSegmenter {
 public:
  explicit ScanSegmenter(const LidarTrackerParams& params);

  // Replaces the last result with this scan's. A malformed scan (no beams, a zero or
  // non-finite step, bad range limits) is refused and the last result is cleared.
  Status Segment(const ScanView& scan);

  std::span<const ScanPoint> points() const { return points_; }
  std::span<const LineSegment> segments() const { return segments_; }
  std::span<const Cluster> clusters() const { return clusters_; }
  std::span<Cluster> mutable_clusters() { return clusters_; }
  // Returns of this scan dropped in groups smaller than min_group_points.
  std::size_t dropped_points() const { return dropped_points_; }

 private:
  struct Group {
    int first;
    int end;
  };
  struct Pending {
    int first;
    int end;
    bool first_free;
    bool last_free;
    int group;
  };

  void PrepareBeams(const ScanView& scan);
  std::size_t WalkStart(const ScanView& scan) const;
  void ExtractGroups(const ScanView& scan);
  void CloseGroup();
  void SplitGroups();
  LineSegment MakeSegment(int first, int end, bool first_free, bool last_free, int first_group,
                          int last_group) const;
  bool TryMerge(const LineSegment& a, const LineSegment& b, LineSegment* merged) const;
  void MergeSegments();
  void BuildClusters();

  LidarTrackerParams params_;

  // Beam directions in the truck frame for the last scan geometry seen.
  double table_angle_min_rad_ = 0.0;
  double table_increment_rad_ = 0.0;
  std::size_t table_beams_ = 0;
  std::vector<double> cos_;
  std::vector<double> sin_;
  std::vector<unsigned char> in_sector_;
  bool full_circle_ = false;
  std::size_t first_outside_ = 0;  // a beam outside the sector (== beams if none)
  double adjacent_ratio_ = 0.0;    // sin(dphi) / sin(lambda - dphi) for neighbour beams
  double abs_increment_rad_ = 0.0;

  std::vector<ScanPoint> points_;
  std::vector<Group> groups_;
  std::vector<Pending> stack_;
  std::vector<LineSegment> segments_;
  std::vector<Cluster> clusters_;
  int group_start_ = 0;
  std::size_t dropped_points_ = 0;
};

}  // namespace cyclops::perception

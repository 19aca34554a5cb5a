#pragma once

// The oracle: what is really there, from the world's state, for a stack fed the truth
// (perception mode `ground_truth`) and for judging every run, whatever its stacks perceived.

#include <cstddef>
#include <optional>
#include <vector>

#include "cyclops/common/geometry.hpp"
#include "cyclops/interfaces/messages.hpp"
#include "cyclops/perception/lidar_types.hpp"
#include "cyclops/sim/track.hpp"
#include "cyclops/sim/world.hpp"

namespace cyclops::sim {

class GroundTruth {
 public:
  // The world, road and lane must outlive the oracle.
  GroundTruth(const World& world, const Road& road, const Lane& lane)
      : world_(world), road_(road), lane_(lane) {}

  // The gap a perfect tracker reports for follower `i`: the preceding trailer's rear-face
  // centre, ahead of this truck's lidar along its heading.
  double Gap(std::size_t i) const;
  // A perfect tracker's verdict on follower `i`'s preceding trailer.
  TrailerEstimate Predecessor(std::size_t i) const;
  // A perfect lidar's verdict on the leader's path: every obstacle's outline, seen whole, in
  // the swept path its perception would search (`path_curvature_per_m`: what it drives).
  std::optional<TrailerEstimate> ObstacleAhead(std::size_t i, double path_curvature_per_m);

  // The lane at truck `i`'s preview point, as a perfect lane detector measures it.
  LanePoint AtPreview(std::size_t i) const;
  // The same as the stack's lane estimate.
  LaneEstimate PerfectLane(std::size_t i) const;

  // A point's distance from the lane's centre, left positive.
  double LateralError(Vec2 p) const;
  bool InCurve(Vec2 p) const;
  double lane_width_m() const { return lane_.width_m; }

 private:
  const World& world_;
  const Road& road_;
  const Lane& lane_;
  std::vector<perception::ScanPoint> outline_;  // ObstacleAhead's scratch
};

}  // namespace cyclops::sim

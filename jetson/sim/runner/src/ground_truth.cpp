#include "ground_truth.hpp"

#include "cyclops/perception/swept_path.hpp"
#include "truck_setup.hpp"

namespace cyclops::sim {
namespace {

// Where truck `t` previews the lane: ahead of its lidar, along its tractor.
Pose2 PreviewPoint(const SimTruck& t) {
  const double ahead = t.spec().geometry.lidar_forward_m + kPreviewAheadOfLidarM;
  const auto& s = t.state();
  return {s.rear_axle + ahead * UnitVector(s.tractor_heading_rad), s.tractor_heading_rad};
}

}  // namespace

double GroundTruth::Gap(std::size_t i) const {
  const SimTruck& me = world_.truck(i);
  const SimTruck& ahead = world_.truck(i - 1);
  const Vec2 face = ahead.body().TrailerRearFaceCentre(ahead.state());
  const Pose2 lidar = me.LidarPose();
  return (face - lidar.position).Dot(UnitVector(lidar.heading_rad));
}

TrailerEstimate GroundTruth::Predecessor(std::size_t i) const {
  const SimTruck& ahead = world_.truck(i - 1);
  const Pose2 lidar = world_.truck(i).LidarPose();
  const Vec2 face = ahead.body().TrailerRearFaceCentre(ahead.state()) - lidar.position;
  TrailerEstimate est;
  est.gap_m = face.Dot(UnitVector(lidar.heading_rad));
  est.lateral_m = face.Dot(LeftNormal(lidar.heading_rad));
  est.stamp = world_.clock().Now();
  return est;
}

std::optional<TrailerEstimate> GroundTruth::ObstacleAhead(std::size_t i,
                                                          double path_curvature_per_m) {
  const Pose2 lidar = world_.truck(i).LidarPose();
  const TruckGeometry& geometry = world_.truck(i).spec().geometry;
  constexpr int kPointsPerEdge = 32;
  outline_.clear();
  for (const Box2& box : world_.ActiveObstacles()) {
    const auto corners = box.Corners();
    for (int k = 0; k < 4 * kPointsPerEdge; ++k) {
      const Vec2 a = corners[static_cast<std::size_t>(k / kPointsPerEdge)];
      const Vec2 b = corners[static_cast<std::size_t>((k / kPointsPerEdge + 1) % 4)];
      const double f = static_cast<double>(k % kPointsPerEdge) / kPointsPerEdge;
      const Vec2 r = a + f * (b - a) - lidar.position;
      perception::ScanPoint p;
      // In the rear-axle frame, as the tracker holds its returns.
      p.position = {r.Dot(UnitVector(lidar.heading_rad)) + geometry.lidar_forward_m,
                    r.Dot(LeftNormal(lidar.heading_rad))};
      outline_.push_back(p);
    }
  }
  const std::optional<perception::PathObstacle> found =
      perception::NearestInSweptPath(outline_, path_curvature_per_m, geometry);
  if (!found) {
    return std::nullopt;
  }
  TrailerEstimate est;
  est.gap_m = found->distance_m;
  est.lateral_m = found->offset_m;
  est.stamp = world_.clock().Now();
  return est;
}

LanePoint GroundTruth::AtPreview(std::size_t i) const {
  return road_.LocateInLane(PreviewPoint(world_.truck(i)), lane_);
}

LaneEstimate GroundTruth::PerfectLane(std::size_t i) const {
  const LanePoint p = AtPreview(i);
  LaneEstimate lane;
  lane.preview_m = world_.truck(i).spec().geometry.lidar_forward_m + kPreviewAheadOfLidarM;
  lane.preview_error_m = p.lateral_error_m;
  lane.heading_error_rad = p.heading_error_rad;
  lane.curvature_per_m = p.curvature_per_m;
  lane.stamp = world_.clock().Now();
  return lane;
}

double GroundTruth::LateralError(Vec2 p) const {
  return road_.LocateInLane({p, 0.0}, lane_).lateral_error_m;
}

bool GroundTruth::InCurve(Vec2 p) const {
  return road_.LocateInLane({p, 0.0}, lane_).in_curve;
}

}  // namespace cyclops::sim

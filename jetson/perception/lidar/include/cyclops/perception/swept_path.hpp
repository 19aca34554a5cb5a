#pragma once

// What stands in the path the truck is about to sweep: the leader's emergency braking looks
// for an obstacle anywhere in it, not only where its lane's centre runs. The path is the rear
// axle's arc of the curvature the truck drives (its lane's, or its steering's), and the swept
// corridor is the tractor's half width plus a margin either side, widened by the trailer's
// off-tracking towards the inside of the bend. The nearest thing in it is the min_points-th
// nearest return inside (a lone noisy return does not stop a platoon; an obstacle even a few
// centimetres wide gives dozens). Distances are along the arc, from the lidar.

#include <optional>
#include <span>

#include "cyclops/common/param_spec.hpp"
#include "cyclops/interfaces/truck_geometry.hpp"
#include "cyclops/perception/lidar_types.hpp"

namespace cyclops::perception {

// The path's width (the tractor's), the trailer's off-tracking (L^2 k / 2) and the scan's origin
// come from the truck geometry.
struct SweptPathParams {
  double margin_m = 0.04;       // either side of the tractor
  double max_distance_m = 4.0;  // farther is the slow-down zone's business at most
  int min_points = 3;
};

// The leader's section `swept_path` (docs/params.md lists it).
const ParamTable<SweptPathParams>& SweptPathParamTable();

struct PathObstacle {
  double distance_m = 0.0;  // along the path, from the lidar
  double offset_m = 0.0;    // of that return from the path, left positive
};

// `points`: the scan's returns in the rear-axle frame (x forward, y left), as the tracker
// mounted where the geometry puts the lidar holds them; distances are from the lidar.
std::optional<PathObstacle> NearestInSweptPath(std::span<const ScanPoint> points,
                                               double path_curvature_per_m,
                                               const TruckGeometry& geometry,
                                               const SweptPathParams& params = {});

}  // namespace cyclops::perception

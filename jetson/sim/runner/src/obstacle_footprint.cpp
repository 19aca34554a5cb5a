#include "cyclops/sim/obstacle_footprint.hpp"

namespace cyclops::sim {

Box2 ObstacleFootprint(const ObstacleSpec& obstacle, const Road& road, const Lane& lane) {
  Box2 box;
  box.centre = road.PointAt(obstacle.s_m, lane.offset_m + obstacle.lateral_m);
  box.heading_rad = road.PoseAt(obstacle.s_m).heading_rad;
  box.length_m = obstacle.length_m;
  box.width_m = obstacle.width_m;
  return box;
}

}  // namespace cyclops::sim

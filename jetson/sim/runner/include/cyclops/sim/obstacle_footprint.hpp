#pragma once

// Where a scenario's obstacle stands on the floor: the link between the scenario file's
// road coordinates and the world's boxes.

#include "cyclops/sim/road.hpp"
#include "cyclops/sim/scenario.hpp"
#include "cyclops/sim/tractor_trailer.hpp"

namespace cyclops::sim {

// The obstacle's footprint: centred `lateral_m` left of `lane`'s centre line at arc length
// `s_m` of `road`, its length along the road's heading there. On a closed road s wraps; on an
// open one it is clamped to the road's ends (the caller checks s against length_m() if that
// matters).
Box2 ObstacleFootprint(const ObstacleSpec& obstacle, const Road& road, const Lane& lane);

}  // namespace cyclops::sim

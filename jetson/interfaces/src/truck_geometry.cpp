#include "cyclops/interfaces/truck_geometry.hpp"

namespace cyclops {
namespace {

using G = TruckGeometry;

// Lengths a 1/14 truck, or one a few times larger, can have; signs as in the struct.
const ParamSpec<G> kRows[] = {
    {"wheelbase_m", [](G& g) -> double& { return g.wheelbase_m; }, "m", 0.05, 2.0,
     "L0: front axle to tandem centre"},
    {"hitch_offset_m", [](G& g) -> double& { return g.hitch_offset_m; }, "m", -1.0, 1.0,
     "M: kingpin behind the tandem centre (negative: ahead of it)"},
    {"trailer_length_m", [](G& g) -> double& { return g.trailer_length_m; }, "m", 0.05, 5.0,
     "L1: kingpin to the trailer's axle-group centre"},
    {"tractor_front_m", [](G& g) -> double& { return g.tractor_front_m; }, "m", 0.0, 1.0,
     "front bumper ahead of the front axle"},
    {"tractor_rear_m", [](G& g) -> double& { return g.tractor_rear_m; }, "m", 0.0, 1.0,
     "tractor frame behind the tandem centre"},
    {"tractor_width_m", [](G& g) -> double& { return g.tractor_width_m; }, "m", 0.02, 1.0,
     "the tractor's width (the swept path's)"},
    {"trailer_front_m", [](G& g) -> double& { return g.trailer_front_m; }, "m", 0.0, 1.0,
     "trailer body ahead of the kingpin"},
    {"trailer_rear_m", [](G& g) -> double& { return g.trailer_rear_m; }, "m", 0.0, 2.0,
     "trailer body behind its axle group (the rear overhang)"},
    {"trailer_width_m", [](G& g) -> double& { return g.trailer_width_m; }, "m", 0.02, 1.0,
     "the trailer's width (its rear face, as the follower's lidar sees it)"},
    {"trailer_height_m", [](G& g) -> double& { return g.trailer_height_m; }, "m", 0.02, 1.0,
     "the trailer's height"},
    {"lidar_forward_m", [](G& g) -> double& { return g.lidar_forward_m; }, "m", -1.0, 2.0,
     "the lidar ahead of the tandem centre: gaps are measured from here"},
};

const ParamTable<G> kTable{"geometry", kRows};

}  // namespace

const ParamTable<TruckGeometry>& TruckGeometryParamTable() {
  return kTable;
}

}  // namespace cyclops

#pragma once

// A proving ground: roads (an oval today; the urban grid's roads and junctions later fit the
// same format), loaded from a track file or built for tests.

#include <string>
#include <vector>

#include "cyclops/common/config.hpp"
#include "cyclops/sim/road.hpp"

namespace cyclops::sim {

class Track {
 public:
  static Result<Track> Load(const std::string& path);
  static Result<Track> FromConfig(const ConfigNode& root);
  explicit Track(std::string name, std::vector<Road> roads)
      : name_(std::move(name)), roads_(std::move(roads)) {}

  const std::string& name() const { return name_; }
  const std::vector<Road>& roads() const { return roads_; }
  const Road* FindRoad(const std::string& id) const;
  // Whether a floor point is painted (on any road).
  bool Painted(Vec2 point) const;
  // Road::PaintCoverage over every road.
  double PaintCoverage(Vec2 point, double footprint_m) const;
  // Road::PaintAround over every road: the most coverage, the least bare floor.
  PaintSample PaintAround(Vec2 point, double footprint_m) const;

 private:
  std::string name_;
  std::vector<Road> roads_;
};

// The K-Track's two-lane cross-section (shared/reference/original-implementation.md §7.2),
// about the centre divider: lanes "inner" (+0.175 m, left of the divider when driving
// counter-clockwise) and "outer" (-0.175 m), 35 cm apart; 2 cm solid edge lines at +-0.35 m; a 2 cm
// dashed divider, dashes 35 cm, gaps 25 cm, the first dash 25 cm in.
std::vector<Lane> KTrackLanes();
std::vector<Marking> KTrackMarkings();

// Parametric roads with the K-Track cross-section, for tests: a straight, a full circle of
// reference radius `radius_m` (driven counter-clockwise), and an S-curve (left arc, then right).
Road StraightRoad(double length_m);
Road CircleRoad(double radius_m);
Road SCurveRoad(double radius_m, double angle_rad);
// The K-Track oval built in code: 7.70 m straights, the divider on R 5.25 m (the file
// config/tracks/k_track_oval.yaml describes the same road).
Road KTrackOval();

}  // namespace cyclops::sim

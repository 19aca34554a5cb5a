#include "cyclops/sim/track.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

namespace cyclops::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Road Build(std::string id, Pose2 start, const std::vector<SegmentSpec>& segments, bool closed) {
  Result<Road> road =
      Road::Create(std::move(id), start, segments, closed, KTrackLanes(), KTrackMarkings());
  return std::move(road).value();  // the builders' numbers are valid by construction
}

Result<Road> ReadRoad(const ConfigNode& node) {
  ConfigReader r(node);
  const std::string id = r.String("id");
  const bool closed = r.BoolOr("closed", false);
  Pose2 start;
  if (const auto s = r.Child("start", true)) {
    ConfigReader sr(*s);
    start.position = {sr.Number("x_m", -1e4, 1e4), sr.Number("y_m", -1e4, 1e4)};
    start.heading_rad = sr.Number("heading_deg", -360.0, 360.0) * kDegree;
    r.Absorb(sr.Finish());
  }
  std::vector<SegmentSpec> segments;
  for (const ConfigNode& s : r.Sequence("segments", true)) {
    ConfigReader sr(s);
    if (sr.Has("line_m")) {
      segments.push_back({sr.Number("line_m", 1e-3, 1e4), 0.0});
    } else {
      const double radius = sr.Number("arc_radius_m", 1e-2, 1e4);
      const double angle = sr.Number("arc_deg", -360.0, 360.0) * kDegree;
      if (angle == 0.0) {
        sr.Fail("arc_deg", "an arc needs a non-zero angle (positive turns left)");
      }
      segments.push_back({radius * std::fabs(angle), (angle > 0.0 ? 1.0 : -1.0) / radius});
    }
    r.Absorb(sr.Finish());
  }
  std::vector<Lane> lanes;
  for (const ConfigNode& l : r.Sequence("lanes", true)) {
    ConfigReader lr(l);
    lanes.push_back(
        {lr.String("id"), lr.Number("offset_m", -100.0, 100.0), lr.Number("width_m", 0.01, 100.0)});
    r.Absorb(lr.Finish());
  }
  std::vector<Marking> markings;
  for (const ConfigNode& m : r.Sequence("markings", false)) {
    ConfigReader mr(m);
    markings.push_back({mr.Number("offset_m", -100.0, 100.0), mr.Number("width_m", 1e-3, 10.0),
                        mr.NumberOr("dash_m", 0.0, 0.0, 100.0),
                        mr.NumberOr("gap_m", 0.0, 0.0, 100.0),
                        mr.NumberOr("first_dash_m", 0.0, 0.0, 100.0)});
    r.Absorb(mr.Finish());
  }
  if (const Status s = r.Finish(); !s.ok()) {
    return s;
  }
  Result<Road> road = Road::Create(id, start, segments, closed, lanes, markings);
  if (!road.ok()) {
    return Status(StatusCode::kInvalidArgument, node.Where() + ": " + road.status().message());
  }
  return road;
}

}  // namespace

Result<Track> Track::Load(const std::string& path) {
  Result<ConfigNode> root = ConfigNode::Load(path);
  if (!root.ok()) {
    return root.status();
  }
  return FromConfig(*root);
}

Result<Track> Track::FromConfig(const ConfigNode& root) {
  ConfigReader r(root);
  const std::string name = r.String("track");
  std::vector<Road> roads;
  for (const ConfigNode& node : r.Sequence("roads", true)) {
    Result<Road> road = ReadRoad(node);
    if (!road.ok()) {
      return road.status();
    }
    roads.push_back(std::move(road).value());
  }
  if (const Status s = r.Finish(); !s.ok()) {
    return s;
  }
  if (roads.empty()) {
    return Status(StatusCode::kInvalidArgument, root.Where("roads") + ": no roads");
  }
  return Track(name, std::move(roads));
}

const Road* Track::FindRoad(const std::string& id) const {
  for (const Road& road : roads_) {
    if (road.id() == id) {
      return &road;
    }
  }
  return nullptr;
}

bool Track::Painted(Vec2 point) const {
  for (const Road& road : roads_) {
    if (road.MarkingAt(point) != nullptr) {
      return true;
    }
  }
  return false;
}

double Track::PaintCoverage(Vec2 point, double footprint_m) const {
  double coverage = 0.0;
  for (const Road& road : roads_) {
    coverage = std::max(coverage, road.PaintCoverage(point, footprint_m));
  }
  return coverage;
}

PaintSample Track::PaintAround(Vec2 point, double footprint_m) const {
  PaintSample around{0.0, std::numeric_limits<double>::infinity()};
  for (const Road& road : roads_) {
    const PaintSample p = road.PaintAround(point, footprint_m);
    around.coverage = std::max(around.coverage, p.coverage);
    around.bare_within_m = std::min(around.bare_within_m, p.bare_within_m);
  }
  return around;
}

std::vector<Lane> KTrackLanes() {
  return {{"inner", 0.175, 0.35}, {"outer", -0.175, 0.35}};
}

std::vector<Marking> KTrackMarkings() {
  return {{0.35, 0.02, 0.0, 0.0, 0.0}, {0.0, 0.02, 0.35, 0.25, 0.25}, {-0.35, 0.02, 0.0, 0.0, 0.0}};
}

Road StraightRoad(double length_m) {
  return Build("straight", {}, {{length_m, 0.0}}, false);
}

Road CircleRoad(double radius_m) {
  return Build("circle", {{0.0, -radius_m}, 0.0},
               {{2.0 * std::numbers::pi * radius_m, 1.0 / radius_m}}, true);
}

Road SCurveRoad(double radius_m, double angle_rad) {
  return Build("s-curve", {},
               {{radius_m * angle_rad, 1.0 / radius_m}, {radius_m * angle_rad, -1.0 / radius_m}},
               false);
}

Road KTrackOval() {
  // The drawing's semicircle centres are (6.00, 6.00) m and (13.70, 6.00) m; the divider runs on
  // R 5.25 m, so the bottom straight is y = 0.75 m, driven towards +x.
  const double r = 5.25;
  return Build(
      "oval", {{6.0, 0.75}, 0.0},
      {{7.70, 0.0}, {std::numbers::pi * r, 1.0 / r}, {7.70, 0.0}, {std::numbers::pi * r, 1.0 / r}},
      true);
}

}  // namespace cyclops::sim

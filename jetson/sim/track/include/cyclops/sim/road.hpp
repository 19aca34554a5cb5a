#pragma once

// A road: a reference line made of straights and constant-curvature arcs, with lanes and
// painted markings as signed offsets from it (positive to the left of the driving direction).
// Exact geometry, so that queries are cheap and the renderer and the tests share one truth.

#include <optional>
#include <string>
#include <vector>

#include "cyclops/common/geometry.hpp"
#include "cyclops/common/status.hpp"

namespace cyclops::sim {

struct SegmentSpec {
  double length_m = 0.0;
  // 0 for a straight; 1/radius, positive turning left.
  double curvature_per_m = 0.0;
};

struct Lane {
  std::string id;
  double offset_m = 0.0;  // of the lane centre
  double width_m = 0.0;
};

struct Marking {
  double offset_m = 0.0;  // of the line's centre
  double width_m = 0.0;
  // A dashed line: dash and gap lengths along the reference, and where the first dash starts.
  // Both 0 for a solid line.
  double dash_m = 0.0;
  double gap_m = 0.0;
  double first_dash_m = 0.0;
};

// How a floor point is painted, for a rasteriser: its coverage, and how far around it the floor
// is certainly bare (every marking farther across than its half width and the footprint's), 0
// where paint is near.
struct PaintSample {
  double coverage = 0.0;
  double bare_within_m = 0.0;
};

// Where a point lies relative to the road.
struct RoadPoint {
  double s_m = 0.0;          // arc length of the nearest reference point
  double offset_m = 0.0;     // signed lateral distance from the reference, left positive
  double heading_rad = 0.0;  // of the reference there
  double curvature_per_m = 0.0;
  int segment = 0;
};

// Where a vehicle is relative to one lane.
struct LanePoint {
  double s_m = 0.0;
  double lateral_error_m = 0.0;    // left of the lane centre positive
  double heading_error_rad = 0.0;  // vehicle heading minus the lane's, wrapped
  double curvature_per_m = 0.0;    // of the lane centre line
  bool in_curve = false;
};

class Road {
 public:
  // Checks the pieces: positive lengths, and for a closed road an end pose that meets the start.
  static Result<Road> Create(std::string id, Pose2 start, const std::vector<SegmentSpec>& segments,
                             bool closed, std::vector<Lane> lanes, std::vector<Marking> markings);

  const std::string& id() const { return id_; }
  double length_m() const { return length_m_; }
  bool closed() const { return closed_; }
  const std::vector<Lane>& lanes() const { return lanes_; }
  const std::vector<Marking>& markings() const { return markings_; }
  const Lane* FindLane(const std::string& id) const;

  // The reference line at arc length s (wrapped on a closed road, clamped on an open one).
  Pose2 PoseAt(double s_m) const;
  double CurvatureAt(double s_m) const;
  // A point at lateral `offset_m` from the reference at s.
  Vec2 PointAt(double s_m, double offset_m) const;

  RoadPoint Locate(Vec2 point) const;
  LanePoint LocateInLane(const Pose2& pose, const Lane& lane) const;
  // Whether a point of the floor is painted, and the marking.
  const Marking* MarkingAt(Vec2 point) const;
  // How much of a square of side `footprint_m` centred on a floor point is painted, 0 to 1:
  // a box filter across and along each marking (the renderer's anti-aliased query).
  double PaintCoverage(Vec2 point, double footprint_m) const;
  // The same, and the bare floor around the point. The lateral offset changes no faster than
  // the point moves (it is a distance to the reference line), so a marking's clearance across
  // is a radius of bare floor.
  PaintSample PaintAround(Vec2 point, double footprint_m) const;

 private:
  struct Piece {
    Pose2 start;
    double s0_m = 0.0;
    double length_m = 0.0;
    double curvature_per_m = 0.0;
    // Every point of the piece lies within half its length of its middle point: a cheap lower
    // bound on the distance to it, so that Locate projects onto few pieces.
    Vec2 middle;
    // UnitVector and LeftNormal of the start heading, and an arc's centre, computed once: the
    // paint's rasteriser projects every texel near a line onto the pieces.
    Vec2 direction;
    Vec2 left;
    Vec2 centre;
  };

  // The nearest point of one piece: arc length within it, signed offset, distance, heading.
  struct Projection {
    double ds_m;
    double offset_m;
    double distance_m;
    double heading_rad;
  };

  Road() = default;
  // Arc length of a located point, continued past the ends of an open road (so that its
  // markings stop there rather than being extended).
  double ExtendedArcLength(const RoadPoint& located, Vec2 point) const;
  static Projection Project(const Piece& piece, Vec2 point);
  double Wrap(double s_m) const;
  const Piece& PieceAt(double s_m) const;
  static Pose2 Advance(const Piece& piece, double ds_m);

  std::string id_;
  std::vector<Piece> pieces_;
  double length_m_ = 0.0;
  bool closed_ = false;
  std::vector<Lane> lanes_;
  std::vector<Marking> markings_;
};

}  // namespace cyclops::sim

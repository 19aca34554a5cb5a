#include "cyclops/sim/road.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cyclops::sim {
namespace {

constexpr double kClosureToleranceM = 1e-6;

// A piece this gently curved is a straight: its arc's centre would be out of reach.
bool Straight(double curvature_per_m) {
  return std::fabs(curvature_per_m) < 1e-12;
}

}  // namespace

Result<Road> Road::Create(std::string id, Pose2 start, const std::vector<SegmentSpec>& segments,
                          bool closed, std::vector<Lane> lanes, std::vector<Marking> markings) {
  if (segments.empty()) {
    return Status(StatusCode::kInvalidArgument, "road '" + id + "' has no segments");
  }
  Road road;
  road.id_ = std::move(id);
  road.closed_ = closed;
  road.lanes_ = std::move(lanes);
  road.markings_ = std::move(markings);
  Pose2 pose = start;
  for (const SegmentSpec& spec : segments) {
    if (!(spec.length_m > 0.0) || !std::isfinite(spec.curvature_per_m)) {
      return Status(StatusCode::kInvalidArgument,
                    "road '" + road.id_ + "': segment " + std::to_string(road.pieces_.size()) +
                        " needs a positive length and a finite curvature");
    }
    Piece piece{pose, road.length_m_, spec.length_m, spec.curvature_per_m, {}, {}, {}, {}};
    piece.direction = UnitVector(pose.heading_rad);
    piece.left = LeftNormal(pose.heading_rad);
    if (!Straight(spec.curvature_per_m)) {
      piece.centre = pose.position + (1.0 / spec.curvature_per_m) * piece.left;
    }
    piece.middle = Advance(piece, 0.5 * spec.length_m).position;
    road.pieces_.push_back(piece);
    road.length_m_ += spec.length_m;
    pose = Advance(piece, spec.length_m);
  }
  if (closed) {
    const double gap = (pose.position - start.position).Norm();
    const double turn = std::fabs(WrapAngle(pose.heading_rad - start.heading_rad));
    if (gap > kClosureToleranceM || turn > kClosureToleranceM) {
      return Status(StatusCode::kInvalidArgument,
                    "road '" + road.id_ + "' is marked closed but ends " + std::to_string(gap) +
                        " m and " + std::to_string(turn) + " rad away from its start");
    }
  }
  for (const Marking& m : road.markings_) {
    if (!(m.width_m > 0.0) || m.dash_m < 0.0 || m.gap_m < 0.0 ||
        (m.dash_m > 0.0) != (m.gap_m > 0.0)) {
      return Status(StatusCode::kInvalidArgument,
                    "road '" + road.id_ +
                        "': a marking needs a positive width, and a dash and a "
                        "gap both positive or both zero");
    }
  }
  return road;
}

const Lane* Road::FindLane(const std::string& id) const {
  for (const Lane& lane : lanes_) {
    if (lane.id == id) {
      return &lane;
    }
  }
  return nullptr;
}

Pose2 Road::Advance(const Piece& piece, double ds_m) {
  const double k = piece.curvature_per_m;
  const double h0 = piece.start.heading_rad;
  if (Straight(k)) {
    return {piece.start.position + ds_m * piece.direction, h0};
  }
  // On an arc: the chord from the centre, turned by k ds.
  const double r = 1.0 / k;
  const double h = h0 + k * ds_m;
  return {piece.centre - r * LeftNormal(h), h};
}

double Road::Wrap(double s_m) const {
  if (closed_) {
    s_m = std::fmod(s_m, length_m_);
    return s_m < 0.0 ? s_m + length_m_ : s_m;
  }
  return std::clamp(s_m, 0.0, length_m_);
}

const Road::Piece& Road::PieceAt(double s_m) const {
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s_m,
                                   [](double s, const Piece& p) { return s < p.s0_m; });
  return it == pieces_.begin() ? pieces_.front() : *(it - 1);
}

Pose2 Road::PoseAt(double s_m) const {
  const double s = Wrap(s_m);
  const Piece& piece = PieceAt(s);
  return Advance(piece, std::min(s - piece.s0_m, piece.length_m));
}

double Road::CurvatureAt(double s_m) const {
  return PieceAt(Wrap(s_m)).curvature_per_m;
}

Vec2 Road::PointAt(double s_m, double offset_m) const {
  const Pose2 p = PoseAt(s_m);
  return p.position + offset_m * LeftNormal(p.heading_rad);
}

Road::Projection Road::Project(const Piece& piece, Vec2 point) {
  const double h0 = piece.start.heading_rad;
  const double k = piece.curvature_per_m;
  double ds = 0.0;
  if (Straight(k)) {
    ds = (point - piece.start.position).Dot(piece.direction);
  } else {
    // The arc point on the ray from the centre through `point` has heading h; its arc length
    // is the turn from the start heading, taken in the direction of travel.
    const double r = 1.0 / k;
    const Vec2 d = point - piece.centre;
    const double h = std::atan2(d.y_m, d.x_m) + (k > 0.0 ? 0.5 : -0.5) * std::numbers::pi;
    double turn = WrapAngle(h - h0);
    if (k > 0.0 && turn < 0.0) {
      turn += 2.0 * std::numbers::pi;
    } else if (k < 0.0 && turn > 0.0) {
      turn -= 2.0 * std::numbers::pi;
    }
    ds = turn / k;
    if (ds <= piece.length_m) {
      // The foot lies on the ray from the centre: no need to walk the arc to it.
      const double dist_centre = d.Norm();
      const double offset = k > 0.0 ? r - dist_centre : dist_centre + r;
      return {ds, offset, std::fabs(offset), h};
    }
  }
  if (ds > piece.length_m) {
    // Beyond the end: the nearer end point (for an arc that may be the start).
    const Vec2 end = Advance(piece, piece.length_m).position;
    ds = (point - end).Norm() <= (point - piece.start.position).Norm() ? piece.length_m : 0.0;
  }
  ds = std::max(ds, 0.0);
  const Pose2 foot = Advance(piece, ds);
  const Vec2 d = point - foot.position;
  const Vec2 normal = Straight(k) ? piece.left : LeftNormal(foot.heading_rad);
  return {ds, d.Dot(normal), d.Norm(), foot.heading_rad};
}

namespace {

// How far `point` can be from a piece at least: from its middle, less half its length. Only a
// bound to skip pieces by, so sqrt will do where Norm's hypot (exact, and several times slower)
// is not needed; the paint's rasteriser locates every texel near a line.
double LowerBound(Vec2 point, Vec2 middle, double length_m) {
  const Vec2 d = point - middle;
  return std::sqrt(d.x_m * d.x_m + d.y_m * d.y_m) - 0.5 * length_m;
}

}  // namespace

RoadPoint Road::Locate(Vec2 point) const {
  RoadPoint best;
  double best_distance = std::numeric_limits<double>::infinity();
  std::size_t best_index = 0;
  // Start with the piece whose middle is nearest, then skip every piece that cannot be nearer.
  std::size_t first = 0;
  double first_bound = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const double bound = LowerBound(point, pieces_[i].middle, pieces_[i].length_m);
    if (bound < first_bound) {
      first_bound = bound;
      first = i;
    }
  }
  for (std::size_t n = 0; n < pieces_.size(); ++n) {
    const std::size_t i = n == 0 ? first : (n <= first ? n - 1 : n);
    if (n > 0 && LowerBound(point, pieces_[i].middle, pieces_[i].length_m) > best_distance) {
      continue;
    }
    const Projection proj = Project(pieces_[i], point);
    // Ties go to the earlier piece, whatever the visiting order.
    if (proj.distance_m < best_distance || (proj.distance_m == best_distance && i < best_index)) {
      best_index = i;
      best_distance = proj.distance_m;
      best = {pieces_[i].s0_m + proj.ds_m, proj.offset_m, WrapAngle(proj.heading_rad),
              pieces_[i].curvature_per_m, static_cast<int>(i)};
    }
  }
  return best;
}

LanePoint Road::LocateInLane(const Pose2& pose, const Lane& lane) const {
  const RoadPoint p = Locate(pose.position);
  LanePoint out;
  out.s_m = p.s_m;
  out.lateral_error_m = p.offset_m - lane.offset_m;
  out.heading_error_rad = WrapAngle(pose.heading_rad - p.heading_rad);
  // A line at offset o from a reference of curvature k has curvature k / (1 - k o).
  out.curvature_per_m = p.curvature_per_m / (1.0 - p.curvature_per_m * lane.offset_m);
  out.in_curve = !Straight(p.curvature_per_m);
  return out;
}

double Road::ExtendedArcLength(const RoadPoint& located, Vec2 point) const {
  if (closed_ || (located.s_m > 0.0 && located.s_m < length_m_)) {
    return located.s_m;
  }
  const Pose2 end = PoseAt(located.s_m);
  return located.s_m + (point - end.position).Dot(UnitVector(end.heading_rad));
}

namespace {

// The part of [x - w/2, x + w/2] inside [lo, hi], as a fraction of w.
double BoxCoverage(double x, double lo, double hi, double w) {
  return std::clamp((std::min(x + 0.5 * w, hi) - std::max(x - 0.5 * w, lo)) / w, 0.0, 1.0);
}

// Position within a dash period, in [0, period).
double DashPhase(const Marking& m, double s_m) {
  const double period = m.dash_m + m.gap_m;
  const double phase = std::fmod(s_m - m.first_dash_m, period);
  return phase < 0.0 ? phase + period : phase;
}

}  // namespace

const Marking* Road::MarkingAt(Vec2 point) const {
  const RoadPoint p = Locate(point);
  const double s = ExtendedArcLength(p, point);
  if (!closed_ && (s < 0.0 || s > length_m_)) {
    return nullptr;
  }
  for (const Marking& m : markings_) {
    if (std::fabs(p.offset_m - m.offset_m) > 0.5 * m.width_m) {
      continue;
    }
    if (m.dash_m <= 0.0 || DashPhase(m, s) < m.dash_m) {
      return &m;
    }
  }
  return nullptr;
}

double Road::PaintCoverage(Vec2 point, double footprint_m) const {
  return PaintAround(point, footprint_m).coverage;
}

PaintSample Road::PaintAround(Vec2 point, double footprint_m) const {
  const RoadPoint p = Locate(point);
  const double s = ExtendedArcLength(p, point);
  const double along_road = closed_ ? 1.0 : BoxCoverage(s, 0.0, length_m_, footprint_m);
  double coverage = 0.0;
  double bare_within_m = std::numeric_limits<double>::infinity();
  for (const Marking& m : markings_) {
    bare_within_m = std::min(bare_within_m,
                             std::fabs(p.offset_m - m.offset_m) - 0.5 * (m.width_m + footprint_m));
    const double across = BoxCoverage(p.offset_m, m.offset_m - 0.5 * m.width_m,
                                      m.offset_m + 0.5 * m.width_m, footprint_m);
    if (across <= 0.0) {
      continue;
    }
    double along = 1.0;
    if (m.dash_m > 0.0) {
      // This period's dash and its neighbours on either side.
      const double phase = DashPhase(m, s);
      const double period = m.dash_m + m.gap_m;
      along = BoxCoverage(phase, 0.0, m.dash_m, footprint_m) +
              BoxCoverage(phase, period, period + m.dash_m, footprint_m) +
              BoxCoverage(phase, -period, m.dash_m - period, footprint_m);
    }
    coverage = std::max(coverage, across * std::min(along, 1.0) * along_road);
  }
  return {coverage, std::max(bare_within_m, 0.0)};
}

}  // namespace cyclops::sim

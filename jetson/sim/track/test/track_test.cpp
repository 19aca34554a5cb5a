#include "cyclops/sim/track.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace cyclops::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(KTrackOval, HasTheDrawingsLength) {
  const Road oval = KTrackOval();
  EXPECT_NEAR(oval.length_m(), 2 * 7.70 + 2 * kPi * 5.25, 1e-12);
  EXPECT_TRUE(oval.closed());
  ASSERT_NE(oval.FindLane("inner"), nullptr);
  EXPECT_DOUBLE_EQ(oval.FindLane("outer")->offset_m, -0.175);
}

TEST(KTrackOval, LocatesPointsOnTheStraight) {
  const RoadPoint p = KTrackOval().Locate({10.0, 0.85});
  EXPECT_NEAR(p.s_m, 4.0, 1e-12);
  EXPECT_NEAR(p.offset_m, 0.10, 1e-12);
  EXPECT_NEAR(p.heading_rad, 0.0, 1e-12);
  EXPECT_EQ(p.curvature_per_m, 0.0);
}

TEST(KTrackOval, LocatesPointsOnTheCurve) {
  // The east end of the right semicircle, on the inner lane's centre.
  const RoadPoint p = KTrackOval().Locate({13.70 + 5.075, 6.0});
  EXPECT_NEAR(p.s_m, 7.70 + 0.5 * kPi * 5.25, 1e-9);
  EXPECT_NEAR(p.offset_m, 0.175, 1e-9);
  EXPECT_NEAR(p.heading_rad, 0.5 * kPi, 1e-9);
  EXPECT_NEAR(p.curvature_per_m, 1.0 / 5.25, 1e-12);
}

TEST(KTrackOval, LaneQueriesGiveTheLaneFrame) {
  const Road oval = KTrackOval();
  const Lane& inner = *oval.FindLane("inner");
  // On the curve, 3 cm outside the inner lane's centre, heading 0.1 rad left of it.
  const double s = 7.70 + 0.25 * kPi * 5.25;
  const Pose2 road = oval.PoseAt(s);
  const Pose2 truck{oval.PointAt(s, inner.offset_m - 0.03), road.heading_rad + 0.1};
  const LanePoint lp = oval.LocateInLane(truck, inner);
  EXPECT_NEAR(lp.s_m, s, 1e-9);
  EXPECT_NEAR(lp.lateral_error_m, -0.03, 1e-9);
  EXPECT_NEAR(lp.heading_error_rad, 0.1, 1e-9);
  EXPECT_NEAR(lp.curvature_per_m, 1.0 / 5.075, 1e-9);
  EXPECT_TRUE(lp.in_curve);
}

TEST(Roads, PointAtAndLocateAreInverses) {
  std::mt19937 rng(3);
  for (const Road& road :
       {KTrackOval(), CircleRoad(2.0), SCurveRoad(3.0, 0.8), StraightRoad(5.0)}) {
    std::uniform_real_distribution<double> s(0.0, road.length_m());
    std::uniform_real_distribution<double> offset(-0.5, 0.5);
    for (int i = 0; i < 2000; ++i) {
      const double si = s(rng);
      const double oi = offset(rng);
      const RoadPoint p = road.Locate(road.PointAt(si, oi));
      ASSERT_NEAR(p.offset_m, oi, 1e-9) << road.id() << " s " << si;
      const double ds = road.closed() ? std::fabs(std::remainder(p.s_m - si, road.length_m()))
                                      : std::fabs(p.s_m - si);
      ASSERT_NEAR(ds, 0.0, 1e-9) << road.id() << " s " << si << " offset " << oi;
    }
  }
}

TEST(Roads, TheSCurveTurnsLeftThenRight) {
  const Road s = SCurveRoad(3.0, 0.5);
  EXPECT_GT(s.CurvatureAt(0.1), 0.0);
  EXPECT_LT(s.CurvatureAt(s.length_m() - 0.1), 0.0);
  EXPECT_NEAR(s.PoseAt(s.length_m()).heading_rad, 0.0, 1e-12);
}

TEST(Markings, FollowTheDrawing) {
  const Road oval = KTrackOval();
  // Edge lines, solid.
  EXPECT_NE(oval.MarkingAt(oval.PointAt(1.0, 0.35)), nullptr);
  EXPECT_NE(oval.MarkingAt(oval.PointAt(20.0, -0.355)), nullptr);
  EXPECT_EQ(oval.MarkingAt(oval.PointAt(1.0, 0.365)), nullptr);
  // The divider: gap for the first 25 cm, then a 35 cm dash, then a 25 cm gap.
  EXPECT_EQ(oval.MarkingAt(oval.PointAt(0.10, 0.0)), nullptr);
  EXPECT_NE(oval.MarkingAt(oval.PointAt(0.30, 0.005)), nullptr);
  EXPECT_NE(oval.MarkingAt(oval.PointAt(0.55, 0.0)), nullptr);
  EXPECT_EQ(oval.MarkingAt(oval.PointAt(0.65, 0.0)), nullptr);
  // Lane centres are bare floor.
  EXPECT_EQ(oval.MarkingAt(oval.PointAt(0.30, 0.175)), nullptr);
}

// The bare floor around a point reaches to the nearest marking's edge, less half the footprint;
// none on or near paint.
TEST(Markings, TheBareFloorAroundAPointReachesTheNearestLine) {
  const Road road = StraightRoad(5.0);
  constexpr double kFootprint = 0.004;
  // A lane centre: 17.5 cm to the line centres either side, each 1 cm wide on that side.
  const PaintSample lane = road.PaintAround(road.PointAt(1.0, 0.175), kFootprint);
  EXPECT_DOUBLE_EQ(lane.coverage, 0.0);
  EXPECT_NEAR(lane.bare_within_m, 0.175 - 0.01 - 0.002, 1e-12);
  // Beside the edge line, and past the road's end (the line stops; the clearance still counts
  // it), and on the divider's gap (dashes are counted as solid).
  EXPECT_NEAR(road.PaintAround(road.PointAt(1.0, 0.5), kFootprint).bare_within_m, 0.138, 1e-12);
  EXPECT_NEAR(road.PaintAround(Vec2{5.1, 0.5}, kFootprint).bare_within_m, 0.138, 1e-12);
  EXPECT_DOUBLE_EQ(road.PaintAround(road.PointAt(0.70, 0.0), kFootprint).bare_within_m, 0.0);
  const PaintSample line = road.PaintAround(road.PointAt(1.0, 0.35), kFootprint);
  EXPECT_DOUBLE_EQ(line.coverage, 1.0);
  EXPECT_DOUBLE_EQ(line.bare_within_m, 0.0);
}

TEST(Markings, CoverageIsTheFractionOfTheFootprintPainted) {
  const Road road = StraightRoad(5.0);
  constexpr double kFootprint = 0.004;
  // Inside the 2 cm edge line, on its edge, just outside.
  EXPECT_DOUBLE_EQ(road.PaintCoverage(road.PointAt(1.0, 0.35), kFootprint), 1.0);
  EXPECT_NEAR(road.PaintCoverage(road.PointAt(1.0, 0.36), kFootprint), 0.5, 1e-9);
  EXPECT_NEAR(road.PaintCoverage(road.PointAt(1.0, 0.361), kFootprint), 0.25, 1e-9);
  EXPECT_DOUBLE_EQ(road.PaintCoverage(road.PointAt(1.0, 0.363), kFootprint), 0.0);
  // The divider's dash ends 0.60 m in; the next begins at 0.85 m.
  EXPECT_NEAR(road.PaintCoverage(road.PointAt(0.60, 0.0), kFootprint), 0.5, 1e-9);
  EXPECT_NEAR(road.PaintCoverage(road.PointAt(0.85, 0.0), kFootprint), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(road.PaintCoverage(road.PointAt(0.70, 0.0), kFootprint), 0.0);
  // A footprint wider than the gap sees both dashes (5 cm of each) and the whole line width.
  EXPECT_NEAR(road.PaintCoverage(road.PointAt(0.725, 0.0), 0.35), (0.02 / 0.35) * (0.1 / 0.35),
              1e-9);
  // Lines stop at the ends of an open road, instead of running on.
  EXPECT_NEAR(road.PaintCoverage(road.PointAt(4.9, 0.35), kFootprint), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(road.PaintCoverage(Vec2{5.1, 0.35}, kFootprint), 0.0);
  EXPECT_DOUBLE_EQ(road.PaintCoverage(Vec2{-0.1, 0.35}, kFootprint), 0.0);
  EXPECT_EQ(road.MarkingAt(Vec2{5.1, 0.35}), nullptr);
  EXPECT_NEAR(road.PaintCoverage(Vec2{5.0, 0.35}, kFootprint), 0.5, 1e-9);
}

TEST(Markings, CoverageAgreesWithThePointQuery) {
  const Track track("oval", {KTrackOval()});
  const Road& oval = track.roads().front();
  for (double s = 0.0; s < oval.length_m(); s += 0.0731) {
    for (double offset = -0.4; offset <= 0.4; offset += 0.0037) {
      const Vec2 p = oval.PointAt(s, offset);
      const double tiny = track.PaintCoverage(p, 1e-7);
      ASSERT_EQ(tiny > 0.5, track.Painted(p)) << s << " " << offset;
    }
  }
}

TEST(TrackFile, TheShippedOvalMatchesTheBuiltOne) {
  const Result<Track> track = Track::Load(CYCLOPS_TRACK_DIR "/k_track_oval.yaml");
  ASSERT_TRUE(track.ok()) << track.status().message();
  const Road* file = track->FindRoad("oval");
  ASSERT_NE(file, nullptr);
  const Road built = KTrackOval();
  EXPECT_NEAR(file->length_m(), built.length_m(), 1e-12);
  for (double s = 0.0; s < built.length_m(); s += 0.37) {
    const Pose2 a = file->PoseAt(s);
    const Pose2 b = built.PoseAt(s);
    ASSERT_NEAR((a.position - b.position).Norm(), 0.0, 1e-9) << s;
  }
  EXPECT_EQ(file->markings().size(), 3u);
}

Status LoadText(const std::string& text) {
  const Result<ConfigNode> node = ConfigNode::Parse(text, "bad.yaml");
  if (!node.ok()) {
    return node.status();
  }
  const Result<Track> track = Track::FromConfig(*node);
  return track.ok() ? Status::Ok() : track.status();
}

TEST(TrackFile, RefusesBadTracksNamingTheKey) {
  const std::string road =
      "track: t\nroads:\n  - id: r\n    start: {x_m: 0, y_m: 0, heading_deg: 0}\n";
  EXPECT_EQ(
      LoadText(road +
               "    segments: [{line_m: -1}]\n    lanes: [{id: a, offset_m: 0, width_m: 1}]\n")
          .message(),
      "bad.yaml: roads[0].segments[0].line_m: -1 is out of range [0.001, 10000]");
  EXPECT_EQ(
      LoadText(
          road +
          "    segments: [{line_m: 1, curve: 2}]\n    lanes: [{id: a, offset_m: 0, width_m: 1}]\n")
          .message(),
      "bad.yaml: roads[0].segments[0].curve: unknown key");
  const Status open = LoadText(road +
                               "    closed: true\n    segments: [{line_m: 1}]\n"
                               "    lanes: [{id: a, offset_m: 0, width_m: 1}]\n");
  EXPECT_NE(open.message().find("roads[0]: road 'r' is marked closed but ends"), std::string::npos);
  EXPECT_EQ(LoadText("track: t\nroads: []\n").message(), "bad.yaml: roads: no roads");
}

}  // namespace
}  // namespace cyclops::sim

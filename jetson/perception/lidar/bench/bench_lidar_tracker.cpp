// Per-scan cost of the trailer tracker: an RPLidar A3 scan (1,600 beams at 0.225 degrees, or
// 1,000 at 0.36) with the trailer's rear face at 0.8 m and clutter (lane barriers, a box in
// the next lane, a wall far ahead). Budget: 50 us per 1,600-beam scan on one core.

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "cyclops/interfaces/truck_geometry.hpp"
#include "cyclops/perception/lidar_tracker.hpp"

namespace {

using cyclops::Vec2;
using cyclops::perception::LidarTracker;
using cyclops::perception::LidarTrackerParams;
using cyclops::perception::ScanView;

struct Wall {
  Vec2 a;
  Vec2 b;
};

// Nearest hit along a ray from the origin, written here so the benchmark needs only the
// library.
double Cast(double heading_rad, const std::vector<Wall>& world) {
  const Vec2 d{std::cos(heading_rad), std::sin(heading_rad)};
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& w : world) {
    const Vec2 e = w.b - w.a;
    const double denom = d.Cross(e);
    if (std::fabs(denom) < 1e-12) {
      continue;
    }
    const double t = w.a.Cross(e) / denom;
    const double u = w.a.Cross(d) / denom;
    if (t > 0.0 && u >= 0.0 && u <= 1.0) {
      best = std::min(best, t);
    }
  }
  return best;
}

void AddBox(std::vector<Wall>& world, Vec2 rear_centre, double width_m, double length_m) {
  const Vec2 rl = rear_centre + Vec2{0.0, 0.5 * width_m};
  const Vec2 rr = rear_centre - Vec2{0.0, 0.5 * width_m};
  const Vec2 fl = rl + Vec2{length_m, 0.0};
  const Vec2 fr = rr + Vec2{length_m, 0.0};
  world.push_back({rr, rl});
  world.push_back({rl, fl});
  world.push_back({fl, fr});
  world.push_back({fr, rr});
}

std::vector<float> MakeScan(int beams, std::uint64_t seed) {
  const double trailer_width_m = cyclops::TruckGeometry{}.trailer_width_m;
  std::vector<Wall> world;
  AddBox(world, {0.8, 0.0}, trailer_width_m, 0.6);   // the trailer
  AddBox(world, {0.5, 0.35}, trailer_width_m, 0.6);  // a truck in the next lane
  world.push_back({{-3.0, -0.55}, {6.0, -0.55}});    // barriers
  world.push_back({{-3.0, 0.9}, {6.0, 0.9}});
  world.push_back({{6.0, -3.0}, {6.0, 3.0}});  // far wall
  AddBox(world, {2.5, -0.3}, 0.05, 0.05);      // a cone
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<float> ranges(static_cast<std::size_t>(beams));
  const double step_rad = 2.0 * std::numbers::pi / beams;
  for (int i = 0; i < beams; ++i) {
    const double r = Cast(i * step_rad, world);
    ranges[static_cast<std::size_t>(i)] = std::isfinite(r)
                                              ? static_cast<float>(r + noise(rng))
                                              : std::numeric_limits<float>::quiet_NaN();
  }
  return ranges;
}

void Run(benchmark::State& state, double sector_half_angle_rad) {
  const int beams = static_cast<int>(state.range(0));
  // A handful of noise draws, cycled, so the work is a real scan's and not a replay of one.
  std::vector<std::vector<float>> scans;
  for (std::uint64_t s = 0; s < 8; ++s) {
    scans.push_back(MakeScan(beams, s));
  }
  LidarTrackerParams params;
  params.sector_half_angle_rad = sector_half_angle_rad;
  LidarTracker tracker(params);
  const double step_rad = 2.0 * std::numbers::pi / beams;
  double stamp_s = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the loop idiom
    const ScanView view{stamp_s, 0.0, step_rad, scans[k % scans.size()], 0.15, 25.0};
    auto result = tracker.Update(view);
    benchmark::DoNotOptimize(result);
    stamp_s += 0.1;
    ++k;
  }
  state.counters["points"] = static_cast<double>(tracker.points().size());
  state.counters["segments"] = static_cast<double>(tracker.segments().size());
  state.counters["gap_m"] = tracker.target().gap_m;
}

// The default +-30 degree front sector.
void BM_TrackerFrontSector(benchmark::State& state) {
  Run(state, 30.0 * std::numbers::pi / 180.0);
}
// Every beam segmented: the worst case (a leader watching all around, the real-data test).
void BM_TrackerWholeTurn(benchmark::State& state) {
  Run(state, std::numbers::pi);
}

BENCHMARK(BM_TrackerFrontSector)->Arg(1600)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TrackerWholeTurn)->Arg(1600)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

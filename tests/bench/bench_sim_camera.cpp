// The camera renderer's cost per whole 640x480 frame on the K-Track, with and without the
// trailer ahead, and the one-off costs (ray table, paint tiles, baked floor tiles). Paper Scenario
// 1 renders 3 trucks x 30 frames per simulated second.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/camera_health.hpp"
#include "cyclops/sim/camera_renderer.hpp"
#include "cyclops/sim/runner.hpp"

namespace cyclops::sim {
namespace {

const Track& Oval() {
  static const Track track("oval", {KTrackOval()});
  return track;
}

// Bakes every floor tile near the road, so that frames are timed in the steady state of a run.
void Warm(const FloorTexture& floor) {
  const Road& road = Oval().roads().front();
  for (double s = 0.0; s < road.length_m(); s += 0.05) {
    for (double offset = -3.0; offset <= 3.0; offset += 0.05) {
      const Vec2 p = road.PointAt(s, offset);
      benchmark::DoNotOptimize(floor.Level(p.x_m, p.y_m));
    }
  }
}

// Frames as the camera drives along the outer lane at 1 m/s, 30 a second, optionally with a
// trailer 1.6 m ahead.
void Drive(benchmark::State& state, CameraRenderer& camera, bool trailer_ahead) {
  const Road& road = Oval().roads().front();
  cv::Mat image;
  double s = 0.0;
  for (auto _ : state) {
    const Pose2 ref = road.PoseAt(s);
    const Pose2 pose{road.PointAt(s, -0.175), ref.heading_rad};
    const Pose2 ahead = road.PoseAt(s + 1.6);
    const SceneBox trailer{
        road.PointAt(s + 1.6 + 0.3, -0.175), ahead.heading_rad, 0.6, 0.2, 0.06, 0.3, 230.0};
    camera.Render(
        pose, trailer_ahead ? std::span<const SceneBox>(&trailer, 1) : std::span<const SceneBox>(),
        image);
    benchmark::DoNotOptimize(image.data);
    s += 1.0 / 30.0;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// As Drive with the trailer ahead, but each frame meets caches that other work has filled, as
// in a run, where two more trucks' frames, perception and physics run between a truck's frames.
void DriveCold(benchmark::State& state, CameraRenderer& camera) {
  const Road& road = Oval().roads().front();
  std::vector<std::uint8_t> other(std::size_t{8} << 20, 1);
  double s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    for (std::size_t i = 0; i < other.size(); i += 64) {
      other[i] = static_cast<std::uint8_t>(other[i] + 1);
    }
    benchmark::DoNotOptimize(other.data());
    state.ResumeTiming();
    const Pose2 ref = road.PoseAt(s);
    const Pose2 pose{road.PointAt(s, -0.175), ref.heading_rad};
    const Pose2 ahead = road.PoseAt(s + 1.6);
    const SceneBox trailer{
        road.PointAt(s + 1.6 + 0.3, -0.175), ahead.heading_rad, 0.6, 0.2, 0.06, 0.3, 230.0};
    benchmark::DoNotOptimize(camera.RenderFrame(pose, std::span<const SceneBox>(&trailer, 1)).data);
    s += 1.0 / 30.0;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// `far`: the floor beyond 1.5 m drawn from the far detail, as the runner draws it.
void BM_CameraFrame(benchmark::State& state) {
  const PaintMap paint(Oval());
  const FloorTexture floor(paint, {}, 1);
  const FloorTexture far_floor(paint, {}, 1, FloorDetail::Far());
  Warm(floor);
  Warm(far_floor);
  CameraConfig config;
  config.intrinsics =
      state.range(0) == 0 ? CameraIntrinsics::WideLens() : CameraIntrinsics::OriginalTruck(0);
  CameraRenderer camera(config, floor, 1,
                        state.range(2) != 0 ? FarFloor{&far_floor, 1.5} : FarFloor{});
  Drive(state, camera, state.range(1) != 0);
  state.counters["floor_tiles"] = static_cast<double>(floor.tiles_baked());
}
BENCHMARK(BM_CameraFrame)
    ->ArgNames({"brown", "trailer", "far"})
    ->Args({0, 0, 0})
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({0, 1, 1})
    ->Unit(benchmark::kMillisecond);

// As the lock-step runner renders for perception: only the pixels the lane detector's
// bird's-eye view reads, on a floor warmed as in a run, with the trailer ahead; `health`: and
// camera health's grid, as the truck's perception reads (its lone pixels drawn one by one).
// The floor beyond the view (and a margin) is drawn from the far detail, as the runner draws it.
void BM_CameraFrameForPerception(benchmark::State& state) {
  const PaintMap paint(Oval());
  const FloorTexture floor(paint, {}, 1);
  const FloorTexture far_floor(paint, {}, 1, FloorDetail::Far());
  Warm(floor);
  Warm(far_floor);
  const CameraConfig config;
  perception::BirdsEyeCalibration calibration;
  calibration.kind = perception::BirdsEyeCalibration::Kind::kMount;
  calibration.intrinsics = config.intrinsics;
  const CameraMount& m = config.mount;
  calibration.pose = {m.forward_m, m.left_m, m.height_m, m.pitch_down_rad, m.yaw_rad, m.roll_rad};
  const auto view = perception::BirdsEyeView::Create(calibration);
  if (!view.ok()) {
    state.SkipWithError(view.status().message().c_str());
    return;
  }
  CameraRenderer camera(config, floor, 1, {&far_floor, FarFloorFrom(config)});
  cv::Mat read = view->footprint().clone();
  if (state.range(0) != 0) {
    read |= perception::CameraHealth().PixelsRead(read.size());
  }
  if (const Status set = camera.SetRegion(read); !set.ok()) {
    state.SkipWithError(set.message().c_str());
    return;
  }
  if (state.range(1) == 0) {
    Drive(state, camera, true);
  } else {
    DriveCold(state, camera);
  }
  state.counters["pixels"] = cv::countNonZero(read);
}
BENCHMARK(BM_CameraFrameForPerception)
    ->ArgNames({"health", "cold"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_CameraSetup(benchmark::State& state) {
  const PaintMap paint(Oval());
  const FloorTexture floor(paint, {}, 1);
  for (auto _ : state) {
    CameraRenderer camera(CameraConfig{}, floor, 1);
    benchmark::DoNotOptimize(&camera);
  }
}
BENCHMARK(BM_CameraSetup)->Unit(benchmark::kMillisecond);

void BM_PaintMapWholeOval(benchmark::State& state) {
  const Road& road = Oval().roads().front();
  for (auto _ : state) {
    const PaintMap paint(Oval());
    for (double s = 0.0; s < road.length_m(); s += 0.05) {
      for (double offset = -0.4; offset <= 0.4; offset += 0.05) {
        const Vec2 p = road.PointAt(s, offset);
        benchmark::DoNotOptimize(paint.Sample(p.x_m, p.y_m));
      }
    }
    state.counters["tiles"] = static_cast<double>(paint.tiles_rasterised());
  }
}
BENCHMARK(BM_PaintMapWholeOval)->Unit(benchmark::kMillisecond);

// What a run pays once per 25.6 cm floor tile (4 mm texels) a camera looks at, over one lap:
// `half_width_cm` 40, the lane's width, mostly painted; 150, the band a truck's wide lens sees
// within the near floor's 1.56 m, mostly bare.
void BM_FloorTilesOfALap(benchmark::State& state) {
  const Road& road = Oval().roads().front();
  const PaintMap paint(Oval());
  const double half_width_m = static_cast<double>(state.range(0)) * 0.01;
  const auto lane_width = [&](const auto& at) {
    for (double s = 0.0; s < road.length_m(); s += 0.05) {
      for (double offset = -half_width_m; offset <= half_width_m; offset += 0.05) {
        const Vec2 p = road.PointAt(s, offset);
        at(p);
      }
    }
  };
  // The paint is rasterised first: this times the floor's own baking.
  lane_width([&](const Vec2& p) { benchmark::DoNotOptimize(paint.Sample(p.x_m, p.y_m)); });
  std::size_t tiles = 0;
  for (auto _ : state) {
    const FloorTexture floor(paint, {}, 1);
    lane_width([&](const Vec2& p) { benchmark::DoNotOptimize(floor.Level(p.x_m, p.y_m)); });
    tiles = floor.tiles_baked();
  }
  state.counters["tiles"] = static_cast<double>(tiles);
  // Inverted rate: seconds per (tile x 1e-6), that is microseconds per tile.
  state.counters["us_per_tile"] = benchmark::Counter(
      static_cast<double>(tiles) * static_cast<double>(state.iterations()) * 1e-6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FloorTilesOfALap)
    ->ArgName("half_width_cm")
    ->Arg(40)
    ->Arg(150)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cyclops::sim
BENCHMARK_MAIN();

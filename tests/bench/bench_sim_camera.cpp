// The camera renderer's cost per 640x480 frame on the K-Track, with and without the trailer
// ahead, and the one-off costs (ray table, paint tiles). Paper Scenario 1 renders 3 trucks x
// 30 frames per simulated second.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "cyclops/sim/camera_renderer.hpp"

namespace cyclops::sim {
namespace {

const Track& Oval() {
  static const Track track("oval", {KTrackOval()});
  return track;
}

// Rasterises every tile near the road, so that frames are timed in the steady state of a run.
void Warm(const PaintMap& paint) {
  const Road& road = Oval().roads().front();
  for (double s = 0.0; s < road.length_m(); s += 0.05) {
    for (double offset = -3.0; offset <= 3.0; offset += 0.05) {
      const Vec2 p = road.PointAt(s, offset);
      benchmark::DoNotOptimize(paint.Sample(p.x_m, p.y_m));
    }
  }
}

void BM_CameraFrame(benchmark::State& state) {
  const PaintMap paint(Oval());
  Warm(paint);
  CameraConfig config;
  config.intrinsics =
      state.range(0) == 0 ? CameraIntrinsics::WideLens() : CameraIntrinsics::OriginalTruck(0);
  CameraRenderer camera(config, paint, 1);
  const Road& road = Oval().roads().front();
  const bool trailer_ahead = state.range(1) != 0;
  cv::Mat image;
  double s = 0.0;
  for (auto _ : state) {
    // Drive along the outer lane at 1 m/s, 30 frames a second.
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
  state.counters["paint_tiles"] = static_cast<double>(paint.tiles_rasterised());
}
BENCHMARK(BM_CameraFrame)
    ->ArgNames({"brown", "trailer"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_CameraSetup(benchmark::State& state) {
  const PaintMap paint(Oval());
  for (auto _ : state) {
    CameraRenderer camera(CameraConfig{}, paint, 1);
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

}  // namespace
}  // namespace cyclops::sim
BENCHMARK_MAIN();

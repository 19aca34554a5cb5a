// Cost of one camera health update per 640 x 480 frame (budget: 0.2 ms on one core).

#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>
#include <vector>

#include "cyclops/perception/camera_health.hpp"

namespace {

// Two noisy frames of a smooth scene, alternated so that every update compares real content.
std::vector<cv::Mat> Frames(int type) {
  cv::RNG rng(1);
  cv::Mat base(480, 640, type);
  rng.fill(base, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(base, base, cv::Size(0, 0), 4.0);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 2; ++i) {
    cv::Mat noise(base.size(), CV_16SC(base.channels()));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
    cv::Mat frame;
    base.convertTo(frame, CV_16S);
    frame += noise;
    frame.convertTo(frame, type);
    frames.push_back(frame);
  }
  return frames;
}

void Run(benchmark::State& state, int type) {
  const std::vector<cv::Mat> frames = Frames(type);
  cyclops::perception::CameraHealth health;
  double t_s = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    cyclops::perception::CameraHealthStatus s = health.Update(frames[i], t_s, 0.8);
    benchmark::DoNotOptimize(s);
    i ^= 1U;
    t_s += 1.0 / 30.0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_CameraHealthGray640x480(benchmark::State& state) {
  Run(state, CV_8UC1);
}
void BM_CameraHealthBgr640x480(benchmark::State& state) {
  Run(state, CV_8UC3);
}

}  // namespace

BENCHMARK(BM_CameraHealthGray640x480)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CameraHealthBgr640x480)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

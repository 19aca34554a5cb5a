// The lane pipeline's cost per 640x480 frame, whole and per stage, on a synthetic track frame
// (the simulator's renderer, a trailer 0.8 m ahead) and on the real Udacity frames resized to
// 640x480. One thread, as on a truck's busy Jetson core. Each on two paths, side by side:
// - portable: vectors forced off, i.e. cv::remap (with OpenCV's own vector code) and the
//   detector's loops as built for the baseline (SSE2 here, NEON on the Jetson);
// - vectors: the CPU's widest kernels, which the label names (AVX-512 or AVX2 on x86, NEON on
//   the Jetson).
//
//   build/release/jetson/perception/lane/bench_lane_detector

#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../test/sim_scene.hpp"
#include "cyclops/common/cpu_features.hpp"
#include "cyclops/perception/lane_detector.hpp"

namespace cyclops::perception {
namespace {

namespace fs = std::filesystem;

// Which path a benchmark runs, and its label: what the widest kernels are here.
void UseVectors(benchmark::State& state, VectorWidth widest, LaneDetector& detector) {
  detector.AllowVectors(widest);
  state.SetLabel(ToString(AtMostCpus(widest)));
}

struct Synthetic {
  testing::SimScene scene;
  cv::Mat frame;
  Occluder face;
  LaneDetector detector;
  Synthetic() : detector(BirdsEyeView::Create(scene.calibration()).value(), LaneDetectorParams{}) {
    const double s = 3.0;
    const Pose2 truck = scene.TruckAt(s, 0.02, 0.01);
    frame = scene.Render(truck, scene.TrailerAhead(s, 0.8)).clone();
    face = scene.FaceSeenFrom(truck, s, 0.8);
  }
};

Synthetic& SyntheticFrame() {
  static Synthetic s;
  return s;
}

struct Real {
  std::vector<cv::Mat> frames;
  std::optional<LaneDetector> detector;
  Real() {
    const fs::path images = fs::path(CYCLOPS_SHARED_DATA) / "udacity" / "test_images";
    const auto root = ConfigNode::Load(std::string(CYCLOPS_SOURCE_DIR) +
                                       "/config/perception/udacity_dashcam.yaml");
    if (!fs::is_directory(images) || !root.ok()) {
      return;
    }
    for (const auto& entry : fs::directory_iterator(images)) {
      cv::Mat raw = cv::imread(entry.path().string(), cv::IMREAD_COLOR);
      cv::Mat frame;
      cv::resize(raw, frame, {640, 480}, 0, 0, cv::INTER_AREA);
      frames.push_back(frame);
    }
    detector.emplace(BirdsEyeView::Create(ParseBirdsEyeCalibration(*root).value()).value(),
                     ParseLaneDetectorParams(root->Child("lane")).value());
  }
};

Real& RealFrames() {
  static Real r;
  return r;
}

void BM_LanePipeline_Synthetic(benchmark::State& state, VectorWidth widest) {
  cv::setNumThreads(1);
  Synthetic& s = SyntheticFrame();
  UseVectors(state, widest, s.detector);
  s.detector.Reset();
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 30.0;
    benchmark::DoNotOptimize(s.detector.Process(s.frame, t, s.face).valid);
  }
}
BENCHMARK_CAPTURE(BM_LanePipeline_Synthetic, portable, VectorWidth::kNone)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LanePipeline_Synthetic, vectors, VectorWidth::k512)
    ->Unit(benchmark::kMicrosecond);

// Every frame from scratch: the histogram and window search, not the prior's.
void BM_LanePipeline_SyntheticNoPrior(benchmark::State& state, VectorWidth widest) {
  cv::setNumThreads(1);
  Synthetic& s = SyntheticFrame();
  UseVectors(state, widest, s.detector);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.detector.Process(s.frame, 0.0, s.face).valid);
    s.detector.Reset();
  }
}
BENCHMARK_CAPTURE(BM_LanePipeline_SyntheticNoPrior, portable, VectorWidth::kNone)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LanePipeline_SyntheticNoPrior, vectors, VectorWidth::k512)
    ->Unit(benchmark::kMicrosecond);

void BM_LanePipeline_Real(benchmark::State& state, VectorWidth widest) {
  cv::setNumThreads(1);
  Real& r = RealFrames();
  if (r.frames.empty()) {
    state.SkipWithError("shared/data/udacity is absent");
    return;
  }
  UseVectors(state, widest, *r.detector);
  std::size_t i = 0;
  for (auto _ : state) {
    // Frames of different scenes: each one is searched from scratch.
    benchmark::DoNotOptimize(r.detector->Process(r.frames[i % r.frames.size()], 0.0, {}).valid);
    r.detector->Reset();
    ++i;
  }
}
BENCHMARK_CAPTURE(BM_LanePipeline_Real, portable, VectorWidth::kNone)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LanePipeline_Real, vectors, VectorWidth::k512)->Unit(benchmark::kMicrosecond);

// The stages on the synthetic frame.
void BM_Stage_Warp(benchmark::State& state, VectorWidth widest) {
  cv::setNumThreads(1);
  Synthetic& s = SyntheticFrame();
  UseVectors(state, widest, s.detector);
  cv::Mat view;
  for (auto _ : state) {
    s.detector.view().Warp(s.frame, view);
    benchmark::DoNotOptimize(view.data);
  }
}
BENCHMARK_CAPTURE(BM_Stage_Warp, portable, VectorWidth::kNone)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage_Warp, vectors, VectorWidth::k512)->Unit(benchmark::kMicrosecond);
// The 256-bit kernels, where the CPU has wider ones too.
BENCHMARK_CAPTURE(BM_Stage_Warp, vectors_256, VectorWidth::k256)->Unit(benchmark::kMicrosecond);

void BM_Stage_BlurAndThreshold(benchmark::State& state) {
  cv::setNumThreads(1);
  Synthetic& s = SyntheticFrame();
  cv::Mat view;
  s.detector.view().Warp(s.frame, view);
  cv::Mat blurred;
  cv::Mat mean;
  cv::Mat diff;
  cv::Mat binary;
  const int box = 25;
  for (auto _ : state) {
    cv::GaussianBlur(view, blurred, {5, 5}, 0.0);
    cv::boxFilter(blurred, mean, CV_8U, {box, box}, {-1, -1}, true, cv::BORDER_REPLICATE);
    cv::subtract(blurred, mean, diff);
    cv::threshold(diff, binary, 30, 1, cv::THRESH_BINARY);
    benchmark::DoNotOptimize(binary.data);
  }
}
BENCHMARK(BM_Stage_BlurAndThreshold)->Unit(benchmark::kMicrosecond);

// The same binarisation (and the valid mask) in the detector's own fused loops.
void BM_Stage_FusedBinarise(benchmark::State& state, VectorWidth widest) {
  Synthetic& s = SyntheticFrame();
  cv::Mat view;
  s.detector.view().Warp(s.frame, view);
  const cv::Mat valid = s.detector.view().valid() / 255;
  ViewBinariser binariser({5, true, 25, 30});
  binariser.AllowVectors(widest);
  state.SetLabel(ToString(AtMostCpus(widest)));
  cv::Mat binary;
  for (auto _ : state) {
    binariser.Apply(view, valid, binary);
    benchmark::DoNotOptimize(binary.data);
  }
}
BENCHMARK_CAPTURE(BM_Stage_FusedBinarise, portable, VectorWidth::kNone)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage_FusedBinarise, vectors, VectorWidth::k512)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage_FusedBinarise, vectors_256, VectorWidth::k256)
    ->Unit(benchmark::kMicrosecond);

// For comparison: the original's two steps, undistortion then a full-frame perspective warp.
void BM_Original_UndistortThenWarp(benchmark::State& state) {
  cv::setNumThreads(1);
  Synthetic& s = SyntheticFrame();
  const CameraIntrinsics in = CameraIntrinsics::OriginalTruck(0);
  const cv::Matx33d k(in.fx_px, 0, in.cx_px, 0, in.fy_px, in.cy_px, 0, 0, 1);
  const cv::Vec<double, 5> dist(in.k[0], in.k[1], 0, 0, in.k[2]);
  cv::Mat map1;
  cv::Mat map2;
  cv::initUndistortRectifyMap(k, dist, cv::Matx33d::eye(), k, {640, 480}, CV_32FC1, map1, map2);
  const std::vector<cv::Point2f> src = {{266, 225}, {374, 225}, {118, 475}, {522, 475}};
  const std::vector<cv::Point2f> dst = {{140, 0}, {500, 0}, {180, 480}, {460, 480}};
  const cv::Mat h = cv::getPerspectiveTransform(src, dst);
  cv::Mat undistorted;
  cv::Mat warped;
  for (auto _ : state) {
    cv::remap(s.frame, undistorted, map1, map2, cv::INTER_LINEAR);
    cv::warpPerspective(undistorted, warped, h, {640, 480});
    benchmark::DoNotOptimize(warped.data);
  }
}
BENCHMARK(BM_Original_UndistortThenWarp)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cyclops::perception

BENCHMARK_MAIN();

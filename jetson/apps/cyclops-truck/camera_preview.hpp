#pragma once

// The truck's lane picture for the control centre (rt/cyclops/camera_preview, docs/viewers.md):
// a few times a second, what the lane detector saw of a frame is copied out on the control
// loop's thread; a worker draws it, scales it down and encodes it as JPEG, and the loop takes
// the result and publishes it. Only the newest picture waits at either end: a slow worker skips
// frames, it never delays the loop.

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/perception/birds_eye.hpp"
#include "cyclops/perception/lane_overlay.hpp"

namespace cyclops::apps {

struct CameraPreviewOptions {
  double rate_hz = 2.0;
  double scale = 0.5;
  int jpeg_quality = 70;
};

class CameraPreview {
 public:
  // `view`: the lane detector's, copied once (it never changes).
  CameraPreview(const CameraPreviewOptions& options, const perception::BirdsEyeView& view);
  ~CameraPreview();
  CameraPreview(const CameraPreview&) = delete;
  CameraPreview& operator=(const CameraPreview&) = delete;

  // Whether a picture is due at `now`; once it is, Offer the frame's.
  bool Due(TimePoint now) const { return now >= next_; }
  void Offer(TimePoint now, perception::LaneOverlayInput input);
  // The newest JPEG made since the last call, if any.
  std::optional<std::vector<std::uint8_t>> Take();

 private:
  void Work();

  CameraPreviewOptions options_;
  perception::BirdsEyeView view_;
  TimePoint next_{};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<perception::LaneOverlayInput> pending_;
  std::optional<std::vector<std::uint8_t>> ready_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace cyclops::apps

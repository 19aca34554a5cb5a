#pragma once

// Where a camera's capture thread leaves the newest frame for the program's loop, which takes
// it without waiting: the hand-off of the cameras that capture on a thread of their own. A
// frame not taken before the next arrives is skipped (counted); an error ends the capture and
// is what Grab says once the last frame has been taken.

#include <cstdint>
#include <mutex>
#include <optional>

#include "cyclops/common/status.hpp"
#include "cyclops/interfaces/sources.hpp"

namespace cyclops::drivers {

class FrameMailbox {
 public:
  // A captured frame; `dropped`: the frames lost before it (by the device, or the sender).
  void Put(CameraFrame frame, std::uint64_t dropped) {
    const std::lock_guard lock(mutex_);
    ++counters_.captured;
    counters_.dropped += dropped;
    if (newest_) {
      ++counters_.skipped;
    }
    newest_ = std::move(frame);
  }

  void Fail(Status error) {
    const std::lock_guard lock(mutex_);
    error_ = std::move(error);
  }

  Result<std::optional<CameraFrame>> Grab() {
    const std::lock_guard lock(mutex_);
    if (newest_) {
      std::optional<CameraFrame> frame = std::move(newest_);
      newest_.reset();
      ++counters_.delivered;
      return frame;
    }
    if (!error_.ok()) {
      return error_;
    }
    return std::optional<CameraFrame>();
  }

  CameraCounters counters() const {
    const std::lock_guard lock(mutex_);
    return counters_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<CameraFrame> newest_;
  Status error_;
  CameraCounters counters_;
};

}  // namespace cyclops::drivers

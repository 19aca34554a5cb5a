#include "camera_preview.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace cyclops::apps {

CameraPreview::CameraPreview(const CameraPreviewOptions& options,
                             const perception::BirdsEyeView& view)
    : options_(options), view_(view), worker_([this] { Work(); }) {}

CameraPreview::~CameraPreview() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void CameraPreview::Offer(TimePoint now, perception::LaneOverlayInput input) {
  next_ = now + std::chrono::duration_cast<Duration>(
                    std::chrono::duration<double>(1.0 / options_.rate_hz));
  {
    const std::lock_guard lock(mutex_);
    pending_ = std::move(input);  // a picture not yet drawn is replaced by the newer one
  }
  wake_.notify_all();
}

std::optional<std::vector<std::uint8_t>> CameraPreview::Take() {
  const std::lock_guard lock(mutex_);
  std::optional<std::vector<std::uint8_t>> out = std::move(ready_);
  ready_.reset();
  return out;
}

void CameraPreview::Work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || pending_.has_value(); });
    if (stopping_) {
      return;
    }
    const perception::LaneOverlayInput input = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    cv::Mat picture = perception::DrawLaneOverlay(view_, input);
    if (options_.scale < 1.0) {
      cv::resize(picture, picture, cv::Size(), options_.scale, options_.scale, cv::INTER_AREA);
    }
    std::vector<std::uint8_t> jpeg;
    const bool encoded =
        cv::imencode(".jpg", picture, jpeg, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
    lock.lock();
    if (encoded) {
      ready_ = std::move(jpeg);
    }
  }
}

}  // namespace cyclops::apps

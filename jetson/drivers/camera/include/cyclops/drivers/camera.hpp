#pragma once

// The truck's front camera, through OpenCV's video I/O (V4L2 on the Jetson, a GStreamer
// pipeline for the CSI camera, or a video file), and a sequence of recorded images for bench
// runs and tests. Both hand out frames at the calibration's size, grey or BGR as captured.

#include <filesystem>
#include <memory>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/truck/sources.hpp"

namespace cyclops::drivers {

// `source`: a device number ("0"), a video file, or a GStreamer pipeline (anything OpenCV's
// VideoCapture opens). Frames of another size than width x height are refused, not resized:
// the calibration belongs to one image size.
class VideoCamera final : public truck::CameraSource {
 public:
  static Result<std::unique_ptr<VideoCamera>> Open(const std::string& source, int width_px,
                                                   int height_px, const Clock& clock);
  Result<std::optional<truck::CameraFrame>> Grab() override;

 private:
  VideoCamera(int width_px, int height_px, const Clock& clock);

  cv::VideoCapture capture_;
  int width_px_;
  int height_px_;
  const Clock& clock_;
};

// The images of a directory (PNG or JPEG, in name order), one per `period`, again from the
// first after the last: a stand-in camera for a truck on the bench.
class ImageSequenceCamera final : public truck::CameraSource {
 public:
  static Result<std::unique_ptr<ImageSequenceCamera>> Open(const std::filesystem::path& dir,
                                                           int width_px, int height_px,
                                                           Duration period, const Clock& clock);
  Result<std::optional<truck::CameraFrame>> Grab() override;
  std::size_t size() const { return frames_.size(); }

 private:
  ImageSequenceCamera(std::vector<cv::Mat> frames, Duration period, const Clock& clock);

  std::vector<cv::Mat> frames_;
  Duration period_;
  const Clock& clock_;
  std::size_t next_ = 0;
  std::optional<TimePoint> last_;
};

// "images:DIR" opens an ImageSequenceCamera at `period`, anything else a VideoCamera.
Result<std::unique_ptr<truck::CameraSource>> OpenCamera(const std::string& source, int width_px,
                                                        int height_px, Duration period,
                                                        const Clock& clock);

}  // namespace cyclops::drivers

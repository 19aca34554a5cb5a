#pragma once

// The truck's front camera, through OpenCV's video I/O (V4L2 on the Jetson, a GStreamer
// pipeline for the CSI camera, or a video file), and a sequence of recorded images for bench
// runs and tests. Both hand out frames at the calibration's size, grey or BGR as captured.

#include <atomic>
#include <filesystem>
#include <memory>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/drivers/frame_mailbox.hpp"
#include "cyclops/interfaces/sources.hpp"

namespace cyclops::drivers {

struct CaptureOptions {
  int width_px = 640;
  int height_px = 480;
  // The device's frame rate; a video file is played at this rate too.
  double fps = 30.0;
  // The device's pixel format (V4L2 FourCC): the ELP camera's uncompressed YUYV by default,
  // "MJPG" for more frames over a slow USB link. Empty: the driver's choice.
  std::string fourcc = "YUYV";
};

// `source`: a device number ("0"), a video file, or a GStreamer pipeline (anything with a
// '!'). Frames of another size than the calibration's are refused, not resized: the
// calibration belongs to one image size.
//
// A capture thread reads the camera as fast as it delivers (a file: at options.fps), stamps
// each frame when it was captured and keeps the newest, so that the program's loop never
// waits on the camera. `clock` is read from that thread: it must be thread-safe (SteadyClock).
class VideoCamera final : public CameraSource {
 public:
  static Result<std::unique_ptr<VideoCamera>> Open(const std::string& source,
                                                   const CaptureOptions& options,
                                                   const Clock& clock);
  ~VideoCamera() override;
  VideoCamera(const VideoCamera&) = delete;
  VideoCamera& operator=(const VideoCamera&) = delete;

  Result<std::optional<CameraFrame>> Grab() override;
  CameraCounters counters() const override;

 private:
  VideoCamera(const CaptureOptions& options, const Clock& clock, bool paced);
  void CaptureLoop();
  // The capture's own stamp of the frame just read (V4L2's buffer time, on the steady clock),
  // or the clock's now; a paced file's frame: when its read started.
  TimePoint StampOfLatest(TimePoint read_started);

  cv::VideoCapture capture_;
  CaptureOptions options_;
  const Clock& clock_;
  bool paced_;  // a file, played at options.fps
  Duration period_;

  FrameMailbox mailbox_;
  std::optional<TimePoint> last_capture_;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: it starts once everything it uses exists
};

// The images of a directory (PNG or JPEG, in name order), one per `period`, again from the
// first after the last: a stand-in camera for a truck on the bench.
class ImageSequenceCamera final : public CameraSource {
 public:
  static Result<std::unique_ptr<ImageSequenceCamera>> Open(const std::filesystem::path& dir,
                                                           int width_px, int height_px,
                                                           Duration period, const Clock& clock);
  Result<std::optional<CameraFrame>> Grab() override;
  CameraCounters counters() const override { return counters_; }
  std::size_t size() const { return frames_.size(); }

 private:
  ImageSequenceCamera(std::vector<cv::Mat> frames, Duration period, const Clock& clock);

  std::vector<cv::Mat> frames_;
  Duration period_;
  const Clock& clock_;
  std::size_t next_ = 0;
  std::optional<TimePoint> last_;
  CameraCounters counters_;
};

// "images:DIR" opens an ImageSequenceCamera at the options' frame rate, "sim:PATH" a SimCamera
// on the Unix socket PATH of `cyclops-sim serve` (sim_camera.hpp; the simulator sets the
// rate), anything else a VideoCamera.
Result<std::unique_ptr<CameraSource>> OpenCamera(const std::string& source,
                                                 const CaptureOptions& options, const Clock& clock);

}  // namespace cyclops::drivers

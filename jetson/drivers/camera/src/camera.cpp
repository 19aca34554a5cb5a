#include "cyclops/drivers/camera.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>

#include "cyclops/drivers/sim_camera.hpp"
#include "cyclops/perception/mat_image.hpp"

namespace cyclops::drivers {
namespace {

Status SizeError(const std::string& what, const cv::Mat& frame, int width_px, int height_px) {
  return Status(StatusCode::kInvalidArgument,
                what + ": a " + std::to_string(frame.cols) + " x " + std::to_string(frame.rows) +
                    " frame, the calibration is for " + std::to_string(width_px) + " x " +
                    std::to_string(height_px));
}

bool IsImage(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

}  // namespace

Result<std::unique_ptr<VideoCamera>> VideoCamera::Open(const std::string& source,
                                                       const CaptureOptions& options,
                                                       const Clock& clock) {
  const bool pipeline = source.find('!') != std::string::npos;
  const bool number =
      !source.empty() && std::all_of(source.begin(), source.end(),
                                     [](unsigned char c) { return std::isdigit(c) != 0; });
  if (!number && !pipeline && !std::filesystem::exists(source)) {
    return Status(StatusCode::kNotFound, "camera '" + source + "': no such device or file");
  }
  if (!(options.fps > 0.0) || (!options.fourcc.empty() && options.fourcc.size() != 4)) {
    return Status(StatusCode::kInvalidArgument,
                  "camera '" + source + "': fps must be positive and fourcc four characters");
  }
  std::unique_ptr<VideoCamera> camera(new VideoCamera(options, clock, !number && !pipeline));
  cv::VideoCapture& capture = camera->capture_;
  // One backend per kind of source, rather than whichever OpenCV tries first.
  const int backend = number ? cv::CAP_V4L2 : pipeline ? cv::CAP_GSTREAMER : cv::CAP_FFMPEG;
  const bool opened =
      number ? capture.open(std::stoi(source), backend) : capture.open(source, backend);
  if (!opened || !capture.isOpened()) {
    return Status(StatusCode::kUnavailable, "camera '" + source + "': cannot be opened");
  }
  if (number) {
    if (!options.fourcc.empty()) {
      const std::string& f = options.fourcc;
      capture.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]));
    }
    capture.set(cv::CAP_PROP_FRAME_WIDTH, options.width_px);
    capture.set(cv::CAP_PROP_FRAME_HEIGHT, options.height_px);
    capture.set(cv::CAP_PROP_FPS, options.fps);
  }
  camera->thread_ = std::thread([c = camera.get()] { c->CaptureLoop(); });
  return camera;
}

VideoCamera::VideoCamera(const CaptureOptions& options, const Clock& clock, bool paced)
    : options_(options),
      clock_(clock),
      paced_(paced),
      period_(
          std::chrono::duration_cast<Duration>(std::chrono::duration<double>(1.0 / options.fps))) {}

VideoCamera::~VideoCamera() {
  stop_ = true;
  if (thread_.joinable()) {
    thread_.join();  // a device read returns within a frame period
  }
}

TimePoint VideoCamera::StampOfLatest(TimePoint read_started) {
  // A file's frame is taken when its period comes, before the decoder's time is spent on it.
  if (paced_) {
    return read_started;
  }
  const TimePoint now = clock_.Now();
  // V4L2 stamps its buffers on CLOCK_MONOTONIC, the steady clock's, in ms here; anything far
  // from now is another clock (a pipeline's running time) and not used.
  const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
  const TimePoint device{
      std::chrono::duration_cast<Duration>(std::chrono::duration<double, std::milli>(ms))};
  const Duration age = now - device;
  return ms > 0.0 && age >= Duration::zero() && age < std::chrono::milliseconds(500) ? device : now;
}

void VideoCamera::CaptureLoop() {
  TimePoint next_due = clock_.Now();
  while (!stop_) {
    if (paced_) {
      const TimePoint now = clock_.Now();
      if (now < next_due) {
        std::this_thread::sleep_for(
            std::min<Duration>(next_due - now, std::chrono::milliseconds(5)));
        continue;
      }
      // A read that came late (the first, which opens the decoder; a busy or emulated core) is
      // not made up for by frames back to back, which no camera sends: the pace starts anew.
      next_due = now - next_due > period_ / 4 ? now + period_ : next_due + period_;
    }
    const TimePoint read_started = clock_.Now();
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
      mailbox_.Fail(Status(StatusCode::kUnavailable,
                           paced_ ? "camera: the video file ended"
                                  : "camera: no frame (unplugged, or the stream ended)"));
      return;
    }
    const TimePoint stamp = StampOfLatest(read_started);
    if (image.cols != options_.width_px || image.rows != options_.height_px) {
      mailbox_.Fail(SizeError("camera", image, options_.width_px, options_.height_px));
      return;
    }
    std::uint64_t dropped = 0;
    if (last_capture_ && stamp - *last_capture_ > period_ * 3 / 2) {
      const auto periods = (stamp - *last_capture_ + period_ / 2) / period_;
      dropped = static_cast<std::uint64_t>(std::max<std::int64_t>(periods - 1, 0));
    }
    last_capture_ = stamp;
    mailbox_.Put(CameraFrame{perception::ShareMat(std::move(image)), stamp}, dropped);
  }
}

Result<std::optional<CameraFrame>> VideoCamera::Grab() {
  return mailbox_.Grab();
}

CameraCounters VideoCamera::counters() const {
  return mailbox_.counters();
}

Result<std::unique_ptr<ImageSequenceCamera>> ImageSequenceCamera::Open(
    const std::filesystem::path& dir, int width_px, int height_px, Duration period,
    const Clock& clock) {
  std::error_code ec;
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && IsImage(entry.path())) {
      paths.push_back(entry.path());
    }
  }
  if (ec) {
    return Status(StatusCode::kNotFound, dir.string() + ": " + ec.message());
  }
  if (paths.empty()) {
    return Status(StatusCode::kNotFound, dir.string() + ": no PNG or JPEG images");
  }
  std::sort(paths.begin(), paths.end());
  std::vector<cv::Mat> frames;
  for (const auto& p : paths) {
    cv::Mat image = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    if (image.empty()) {
      return Status(StatusCode::kInvalidArgument, p.string() + ": not a readable image");
    }
    if (image.cols != width_px || image.rows != height_px) {
      return SizeError(p.string(), image, width_px, height_px);
    }
    frames.push_back(std::move(image));
  }
  return std::unique_ptr<ImageSequenceCamera>(
      new ImageSequenceCamera(std::move(frames), period, clock));
}

ImageSequenceCamera::ImageSequenceCamera(std::vector<cv::Mat> frames, Duration period,
                                         const Clock& clock)
    : frames_(std::move(frames)), period_(period), clock_(clock) {}

Result<std::optional<CameraFrame>> ImageSequenceCamera::Grab() {
  const TimePoint now = clock_.Now();
  if (last_ && now - *last_ < period_) {
    return std::optional<CameraFrame>();
  }
  last_ = now;
  ++counters_.captured;
  ++counters_.delivered;
  CameraFrame frame{perception::ShareMat(frames_[next_].clone()), now};
  next_ = (next_ + 1) % frames_.size();
  return std::optional(std::move(frame));
}

Result<std::unique_ptr<CameraSource>> OpenCamera(const std::string& source,
                                                 const CaptureOptions& options,
                                                 const Clock& clock) {
  constexpr std::string_view kImages = "images:";
  if (source.starts_with(kImages)) {
    if (!(options.fps > 0.0)) {
      return Status(StatusCode::kInvalidArgument, "camera '" + source + "': fps must be positive");
    }
    const auto period =
        std::chrono::duration_cast<Duration>(std::chrono::duration<double>(1.0 / options.fps));
    auto camera = ImageSequenceCamera::Open(source.substr(kImages.size()), options.width_px,
                                            options.height_px, period, clock);
    if (!camera.ok()) {
      return camera.status();
    }
    return std::unique_ptr<CameraSource>(std::move(camera).value());
  }
  constexpr std::string_view kSim = "sim:";
  if (source.starts_with(kSim)) {
    auto camera =
        SimCamera::Open(source.substr(kSim.size()), options.width_px, options.height_px, clock);
    if (!camera.ok()) {
      return camera.status();
    }
    return std::unique_ptr<CameraSource>(std::move(camera).value());
  }
  auto camera = VideoCamera::Open(source, options, clock);
  if (!camera.ok()) {
    return camera.status();
  }
  return std::unique_ptr<CameraSource>(std::move(camera).value());
}

}  // namespace cyclops::drivers

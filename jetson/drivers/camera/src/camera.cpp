#include "cyclops/drivers/camera.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>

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

Result<std::unique_ptr<VideoCamera>> VideoCamera::Open(const std::string& source, int width_px,
                                                       int height_px, const Clock& clock) {
  const bool pipeline = source.find('!') != std::string::npos;
  const bool number =
      !source.empty() && std::all_of(source.begin(), source.end(),
                                     [](unsigned char c) { return std::isdigit(c) != 0; });
  if (!number && !pipeline && !std::filesystem::exists(source)) {
    return Status(StatusCode::kNotFound, "camera '" + source + "': no such device or file");
  }
  std::unique_ptr<VideoCamera> camera(new VideoCamera(width_px, height_px, clock));
  cv::VideoCapture& capture = camera->capture_;
  const bool opened = number ? capture.open(std::stoi(source)) : capture.open(source);
  if (!opened || !capture.isOpened()) {
    return Status(StatusCode::kUnavailable, "camera '" + source + "': cannot be opened");
  }
  if (number) {
    capture.set(cv::CAP_PROP_FRAME_WIDTH, width_px);
    capture.set(cv::CAP_PROP_FRAME_HEIGHT, height_px);
  }
  return camera;
}

VideoCamera::VideoCamera(int width_px, int height_px, const Clock& clock)
    : width_px_(width_px), height_px_(height_px), clock_(clock) {}

Result<std::optional<truck::CameraFrame>> VideoCamera::Grab() {
  truck::CameraFrame frame;
  if (!capture_.read(frame.image) || frame.image.empty()) {
    return Status(StatusCode::kUnavailable, "camera: no frame (unplugged, or the file ended)");
  }
  frame.stamp = clock_.Now();
  if (frame.image.cols != width_px_ || frame.image.rows != height_px_) {
    return SizeError("camera", frame.image, width_px_, height_px_);
  }
  return std::optional(std::move(frame));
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

Result<std::optional<truck::CameraFrame>> ImageSequenceCamera::Grab() {
  const TimePoint now = clock_.Now();
  if (last_ && now - *last_ < period_) {
    return std::optional<truck::CameraFrame>();
  }
  last_ = now;
  truck::CameraFrame frame{frames_[next_].clone(), now};
  next_ = (next_ + 1) % frames_.size();
  return std::optional(std::move(frame));
}

Result<std::unique_ptr<truck::CameraSource>> OpenCamera(const std::string& source, int width_px,
                                                        int height_px, Duration period,
                                                        const Clock& clock) {
  constexpr std::string_view kImages = "images:";
  if (source.starts_with(kImages)) {
    auto camera = ImageSequenceCamera::Open(source.substr(kImages.size()), width_px, height_px,
                                            period, clock);
    if (!camera.ok()) {
      return camera.status();
    }
    return std::unique_ptr<truck::CameraSource>(std::move(camera).value());
  }
  auto camera = VideoCamera::Open(source, width_px, height_px, clock);
  if (!camera.ok()) {
    return camera.status();
  }
  return std::unique_ptr<truck::CameraSource>(std::move(camera).value());
}

}  // namespace cyclops::drivers

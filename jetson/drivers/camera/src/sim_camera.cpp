#include "cyclops/drivers/sim_camera.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <opencv2/core/mat.hpp>
#include <span>
#include <system_error>
#include <utility>

#include "cyclops/common/frame_wire.hpp"
#include "cyclops/perception/mat_image.hpp"

namespace cyclops::drivers {
namespace {

// How long the reader waits in one poll: the longest a stop waits for it.
constexpr int kPollTimeoutMs = 20;
constexpr auto kConnectRetryPeriod = std::chrono::milliseconds(50);

std::string ErrnoText(int err) {
  return std::generic_category().message(err);
}

}  // namespace

Result<std::unique_ptr<SimCamera>> SimCamera::Open(const std::string& socket_path, int width_px,
                                                   int height_px, const Clock& clock,
                                                   Duration connect_timeout) {
  std::string name = "camera sim:" + socket_path;
  if (width_px <= 0 || height_px <= 0) {
    return Status(StatusCode::kInvalidArgument, name + ": the calibration's size must be positive");
  }
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (socket_path.empty() || socket_path.size() >= sizeof(address.sun_path)) {
    return Status(StatusCode::kInvalidArgument, name + ": a socket path must have 1 to " +
                                                    std::to_string(sizeof(address.sun_path) - 1) +
                                                    " bytes");
  }
  std::copy(socket_path.begin(), socket_path.end(), address.sun_path);

  // Real time, not `clock`: this waits on another process, and a test's clock may stand still.
  const auto give_up = std::chrono::steady_clock::now() + connect_timeout;
  while (true) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
      return Status(StatusCode::kInternal, name + ": socket: " + ErrnoText(errno));
    }
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0) {
      return std::unique_ptr<SimCamera>(
          new SimCamera(fd, std::move(name), width_px, height_px, clock));
    }
    const int err = errno;
    ::close(fd);
    // Not there yet, or not listening yet: the simulator is starting. Anything else (a file
    // that is no socket, no permission) will not mend itself.
    const bool starting = err == ENOENT || err == ECONNREFUSED || err == EAGAIN || err == EINTR;
    const auto now = std::chrono::steady_clock::now();
    if (!starting || now >= give_up) {
      return Status(StatusCode::kUnavailable,
                    name + ": cannot connect to the simulator: " + ErrnoText(err));
    }
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(kConnectRetryPeriod, give_up - now));
  }
}

SimCamera::SimCamera(int fd, std::string name, int width_px, int height_px, const Clock& clock)
    : fd_(fd),
      name_(std::move(name)),
      width_px_(width_px),
      height_px_(height_px),
      clock_(clock),
      thread_([this] { ReadLoop(); }) {}

SimCamera::~SimCamera() {
  stop_ = true;
  if (thread_.joinable()) {
    thread_.join();  // the reader sees the stop within one poll
  }
  ::close(fd_);
}

void SimCamera::ReadLoop() {
  while (!stop_) {
    Status status = ReadFrame();
    if (!status.ok()) {
      mailbox_.Fail(std::move(status));
      return;
    }
  }
}

Status SimCamera::ReadFully(std::span<std::uint8_t> out) {
  std::size_t done = 0;
  while (done < out.size()) {
    if (stop_) {
      return Status(StatusCode::kUnavailable, name_ + ": closed");
    }
    pollfd ready{fd_, POLLIN, 0};
    const int n = ::poll(&ready, 1, kPollTimeoutMs);
    if (n < 0 && errno != EINTR) {
      return Status(StatusCode::kUnavailable, name_ + ": poll: " + ErrnoText(errno));
    }
    if (n <= 0) {
      continue;
    }
    const std::span<std::uint8_t> rest = out.subspan(done);
    const ssize_t got = ::read(fd_, rest.data(), rest.size());
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) {
        continue;
      }
      return Status(StatusCode::kUnavailable, name_ + ": read: " + ErrnoText(errno));
    }
    if (got == 0) {
      return Status(StatusCode::kUnavailable, name_ + ": the simulator closed the stream");
    }
    done += static_cast<std::size_t>(got);
  }
  return Status::Ok();
}

Status SimCamera::ReadFrame() {
  std::array<std::uint8_t, kFrameHeaderBytes> raw{};
  if (Status status = ReadFully(raw); !status.ok()) {
    return status;
  }
  const Result<FrameHeader> header = DecodeFrameHeader(raw);
  if (!header.ok()) {
    return Status(StatusCode::kDataLoss, name_ + ": " + header.status().message());
  }
  // Checked before the pixels are read: a frame of another size is the wrong simulator
  // configuration, not a passing fault, and the calibration belongs to one image size.
  if (header->width_px != static_cast<std::uint32_t>(width_px_) ||
      header->height_px != static_cast<std::uint32_t>(height_px_)) {
    return Status(StatusCode::kInvalidArgument,
                  name_ + ": a " + std::to_string(header->width_px) + " x " +
                      std::to_string(header->height_px) + " frame, the calibration is for " +
                      std::to_string(width_px_) + " x " + std::to_string(height_px_));
  }
  cv::Mat image(height_px_, width_px_, header->channels == 3 ? CV_8UC3 : CV_8UC1);
  if (Status status = ReadFully(std::span(image.data, header->pixel_bytes())); !status.ok()) {
    return status;
  }
  const TimePoint stamp = clock_.Now();

  // Only forward jumps count: a sequence that goes back is a simulator that started again.
  std::uint64_t dropped = 0;
  if (last_sequence_ && header->sequence > *last_sequence_) {
    dropped = header->sequence - *last_sequence_ - 1;
  }
  last_sequence_ = header->sequence;
  mailbox_.Put(CameraFrame{perception::ShareMat(std::move(image)), stamp}, dropped);
  return Status::Ok();
}

Result<std::optional<CameraFrame>> SimCamera::Grab() {
  return mailbox_.Grab();
}

CameraCounters SimCamera::counters() const {
  return mailbox_.counters();
}

}  // namespace cyclops::drivers

#include "frame_server.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "cyclops/common/frame_wire.hpp"

namespace cyclops::apps {

Result<std::unique_ptr<FrameServer>> FrameServer::Listen(const std::string& path) {
  sockaddr_un address{};
  if (path.size() >= sizeof(address.sun_path)) {
    return Status(StatusCode::kInvalidArgument, path + ": too long for a Unix socket path (" +
                                                    std::to_string(sizeof(address.sun_path) - 1) +
                                                    " characters at most)");
  }
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return Status(StatusCode::kUnavailable, path + ": socket: " + std::strerror(errno));
  }
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  unlink(path.c_str());
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the sockets API
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 ||
      listen(fd, 1) != 0) {
    Status status(StatusCode::kUnavailable, path + ": " + std::strerror(errno));
    close(fd);
    return status;
  }
  return std::unique_ptr<FrameServer>(new FrameServer(fd, path));
}

FrameServer::FrameServer(int listen_fd, std::string path)
    : listen_fd_(listen_fd), path_(std::move(path)) {}

FrameServer::~FrameServer() {
  Disconnect();
  close(listen_fd_);
  unlink(path_.c_str());
}

void FrameServer::Accept() {
  if (client_fd_ >= 0) {
    return;
  }
  const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (fd >= 0) {
    client_fd_ = fd;
    pending_.clear();
    pending_sent_ = 0;
    ++counters_.connections;
  }
}

void FrameServer::Disconnect() {
  if (client_fd_ >= 0) {
    close(client_fd_);
    client_fd_ = -1;
  }
  pending_.clear();
  pending_sent_ = 0;
}

void FrameServer::Flush() {
  Accept();
  while (client_fd_ >= 0 && pending_sent_ < pending_.size()) {
    const ssize_t n = send(client_fd_, pending_.data() + pending_sent_,
                           pending_.size() - pending_sent_, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      pending_sent_ += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      return;
    } else {
      Disconnect();  // the truck went away; the next one to connect starts afresh
    }
  }
  if (!pending_.empty() && pending_sent_ == pending_.size()) {
    pending_.clear();
    pending_sent_ = 0;
    ++counters_.sent;
  }
}

void FrameServer::Offer(const cv::Mat& frame, std::uint64_t capture_ns) {
  ++counters_.offered;
  const std::uint32_t sequence = sequence_++;
  Flush();
  if (client_fd_ < 0 || !pending_.empty()) {
    ++counters_.dropped;
    return;
  }
  const cv::Mat pixels = frame.isContinuous() ? frame : frame.clone();
  const FrameHeader header{static_cast<std::uint32_t>(pixels.cols),
                           static_cast<std::uint32_t>(pixels.rows),
                           static_cast<std::uint32_t>(pixels.channels()), sequence, capture_ns};
  const auto head = EncodeFrameHeader(header);
  pending_.assign(head.begin(), head.end());
  pending_.insert(pending_.end(), pixels.datastart, pixels.dataend);
  Flush();
}

}  // namespace cyclops::apps

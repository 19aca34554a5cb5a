#pragma once

// The served simulator's end of a truck's camera cable: a Unix-domain stream socket that one
// truck process (its `sim:PATH` camera) connects to, and that carries each frame the simulated
// camera takes in the format of cyclops/common/frame_wire.hpp. The world never waits for a
// truck: a reader still taking the previous frame misses the next one, and the frame's
// sequence number tells it so.

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "cyclops/common/status.hpp"

namespace cyclops::apps {

struct FrameServerCounters {
  std::uint64_t offered = 0;
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;      // no reader, or the reader had not taken the previous one
  std::uint64_t connections = 0;  // readers accepted (a truck that restarts comes back)
};

class FrameServer {
 public:
  // Listens at `path`, replacing a socket left there by an earlier run.
  static Result<std::unique_ptr<FrameServer>> Listen(const std::string& path);
  ~FrameServer();
  FrameServer(const FrameServer&) = delete;
  FrameServer& operator=(const FrameServer&) = delete;

  // An 8-bit frame (grey or BGR) taken at `capture_ns`. Never waits.
  void Offer(const cv::Mat& frame, std::uint64_t capture_ns);
  // Sends what the socket takes now of a frame under way, and accepts a waiting reader.
  void Flush();

  const std::string& path() const { return path_; }
  bool connected() const { return client_fd_ >= 0; }
  FrameServerCounters counters() const { return counters_; }

 private:
  FrameServer(int listen_fd, std::string path);
  void Accept();
  void Disconnect();

  int listen_fd_;
  int client_fd_ = -1;
  std::string path_;
  std::vector<std::uint8_t> pending_;  // the frame under way
  std::size_t pending_sent_ = 0;
  std::uint32_t sequence_ = 0;
  FrameServerCounters counters_;
};

}  // namespace cyclops::apps

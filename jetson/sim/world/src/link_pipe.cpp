#include "cyclops/sim/link_pipe.hpp"

#include <algorithm>

namespace cyclops::sim {
namespace {

std::size_t Drain(std::deque<std::uint8_t>& queue, std::span<std::uint8_t> out) {
  const std::size_t n = std::min(out.size(), queue.size());
  std::copy_n(queue.begin(), n, out.begin());
  queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(n));
  return n;
}

}  // namespace

std::size_t LinkPipe::FirmwareEnd::Read(std::span<std::uint8_t> buffer) {
  return Drain(pipe_.to_firmware_, buffer);
}

std::size_t LinkPipe::FirmwareEnd::WritableBytes() const {
  return kFirmwareTxRing - std::min(kFirmwareTxRing, pipe_.to_host_.size());
}

void LinkPipe::FirmwareEnd::Write(std::span<const std::uint8_t> bytes) {
  if (pipe_.connected_) {
    pipe_.to_host_.insert(pipe_.to_host_.end(), bytes.begin(), bytes.end());
  }
}

Result<std::size_t> LinkPipe::HostEnd::Read(std::span<std::uint8_t> buffer,
                                            std::chrono::milliseconds) {
  return Drain(pipe_.to_host_, buffer);
}

Status LinkPipe::HostEnd::Write(std::span<const std::uint8_t> bytes) {
  if (pipe_.connected_) {
    pipe_.to_firmware_.insert(pipe_.to_firmware_.end(), bytes.begin(), bytes.end());
  }
  return Status::Ok();
}

}  // namespace cyclops::sim

#pragma once

// The serial cable between a simulated truck's Jetson and its OpenCR, in memory: the firmware
// core sees a UART (hal::ByteChannel), the Jetson side a ByteStream, and the simulator can cut
// it (link-loss faults).

#include <cstddef>
#include <cstdint>
#include <deque>

#include "cyclops/common/byte_stream.hpp"
#include "cyclops/fw/hal/byte_channel.hpp"

namespace cyclops::sim {

class LinkPipe {
 public:
  // The OpenCR's end.
  class FirmwareEnd final : public fw::hal::ByteChannel {
   public:
    explicit FirmwareEnd(LinkPipe& pipe) : pipe_(pipe) {}
    std::size_t Read(std::span<std::uint8_t> buffer) override;
    std::size_t WritableBytes() const override;
    void Write(std::span<const std::uint8_t> bytes) override;

   private:
    LinkPipe& pipe_;
  };

  // The Jetson's end; never waits (the simulator steps time itself).
  class HostEnd final : public ByteStream {
   public:
    explicit HostEnd(LinkPipe& pipe) : pipe_(pipe) {}
    Result<std::size_t> Read(std::span<std::uint8_t> buffer,
                             std::chrono::milliseconds timeout) override;
    Status Write(std::span<const std::uint8_t> bytes) override;

   private:
    LinkPipe& pipe_;
  };

  // The size of the firmware's transmit ring, as on the board.
  static constexpr std::size_t kFirmwareTxRing = 2048;

  FirmwareEnd& firmware() { return firmware_; }
  HostEnd& host() { return host_; }
  // A cut cable: bytes written either way are lost until it is restored.
  void set_connected(bool connected) { connected_ = connected; }
  bool connected() const { return connected_; }

 private:
  std::deque<std::uint8_t> to_firmware_;
  std::deque<std::uint8_t> to_host_;
  bool connected_ = true;
  FirmwareEnd firmware_{*this};
  HostEnd host_{*this};
};

}  // namespace cyclops::sim

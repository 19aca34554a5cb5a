#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "cyclops/fw/hal/byte_channel.hpp"

namespace cyclops::fw::host {

// The OpenCR's UART, as a Linux pseudo-terminal: the Jetson side opens the slave like a serial
// port. Transmit goes through a ring of the size a UART driver would have, so a host that stops
// reading makes the firmware count overflows as it would on the board.
class PtyChannel final : public hal::ByteChannel {
 public:
  static constexpr std::size_t kTxRingSize = 2048;

  // Opens a pty pair; `link_path`, if not empty, becomes a symlink to the slave.
  static PtyChannel Open(const std::string& link_path);
  PtyChannel(PtyChannel&& other) noexcept;
  PtyChannel& operator=(PtyChannel&&) = delete;
  ~PtyChannel();

  const std::string& slave_path() const { return slave_path_; }
  int master_fd() const { return master_fd_; }

  std::size_t Read(std::span<std::uint8_t> buffer) override;
  std::size_t WritableBytes() const override { return kTxRingSize - tx_size_; }
  void Write(std::span<const std::uint8_t> bytes) override;
  // Moves queued bytes into the pty as far as it takes them.
  void Flush();

 private:
  PtyChannel(int master_fd, int slave_fd, std::string slave_path, std::string link_path);

  int master_fd_;
  int slave_fd_;
  std::string slave_path_;
  std::string link_path_;
  std::array<std::uint8_t, kTxRingSize> tx_{};
  std::size_t tx_head_ = 0;
  std::size_t tx_size_ = 0;
};

}  // namespace cyclops::fw::host

#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "cyclops/common/byte_stream.hpp"
#include "cyclops/common/clock.hpp"

struct sp_port;

namespace cyclops::drivers {

struct SerialOptions {
  // 921600 baud: 0.16 % off on the OpenCR's USART6 from 108 MHz; ignored on USB CDC and ptys.
  int baud_rate = 921600;
  // How long a write may block before it fails (a full frame takes ~3 ms at 921600 baud).
  std::chrono::milliseconds write_timeout{50};
  // Backoff between reconnection attempts after the port went away, doubling up to the max.
  std::chrono::milliseconds reconnect_initial{100};
  std::chrono::milliseconds reconnect_max{2000};
};

// A serial port through libserialport: 8N1, no flow control, non-blocking reads. The port is
// locked (flock) so that two Cyclops processes cannot share one truck. When the device goes
// away (USB unplug), reads and writes report it and the port reopens itself with backoff.
class SerialPort final : public ByteStream {
 public:
  // Opens `path` (symlinks such as /dev/serial/by-id/... are resolved). The error names the
  // port and the cause: missing, busy, no permission, or not a serial port.
  static Result<std::unique_ptr<SerialPort>> Open(const std::string& path,
                                                  const SerialOptions& options = {},
                                                  const Clock* clock = nullptr);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  Result<std::size_t> Read(std::span<std::uint8_t> buffer,
                           std::chrono::milliseconds timeout) override;
  Status Write(std::span<const std::uint8_t> bytes) override;

  bool connected() const { return port_ != nullptr; }
  const std::string& path() const { return path_; }
  std::uint32_t reconnects() const { return reconnects_; }

 private:
  SerialPort(std::string path, const SerialOptions& options, const Clock& clock, sp_port* port,
             int fd);

  void Disconnect(const std::string& why);
  bool TryReconnect();

  std::string path_;
  SerialOptions options_;
  const Clock& clock_;
  sp_port* port_;
  int fd_;
  std::string disconnect_reason_;
  std::chrono::milliseconds backoff_{};
  TimePoint next_attempt_{};
  std::uint32_t reconnects_ = 0;
};

}  // namespace cyclops::drivers

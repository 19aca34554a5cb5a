#pragma once

// cyclops-truck's lidar on a truck: the RPLidar A3 driver on its USB serial adapter, polled each
// time the program takes the revolutions, which it hands on in the truck stack's terms.

#include <memory>
#include <string>
#include <vector>

#include "cyclops/common/byte_stream.hpp"
#include "cyclops/common/clock.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/drivers/rplidar.hpp"
#include "cyclops/interfaces/sources.hpp"

namespace cyclops::apps {

class RplidarSource final : public LidarSource {
 public:
  static constexpr int kA3BaudRate = 256000;

  // Opens the serial port at `path` (a /dev/serial/by-id name survives a replug; the port
  // reopens itself after one) and starts the driver on it. The error names the port or the
  // bad setting.
  static Result<std::unique_ptr<RplidarSource>> Open(const std::string& path,
                                                     const drivers::RplidarConfig& config,
                                                     const Clock& clock,
                                                     int baud_rate = kA3BaudRate);
  // The same over any stream: a pty, a simulated cable, a test's.
  static Result<std::unique_ptr<RplidarSource>> Create(std::unique_ptr<ByteStream> stream,
                                                       const drivers::RplidarConfig& config,
                                                       const Clock& clock);
  // Stops the scan and the motor.
  ~RplidarSource() override;
  RplidarSource(const RplidarSource&) = delete;
  RplidarSource& operator=(const RplidarSource&) = delete;

  // Polls the driver; the revolutions completed since the last call, oldest first.
  std::vector<LidarRevolution> Take() override;

  // State, reason, counters and device info, for the program's log.
  const drivers::Rplidar& driver() const { return *driver_; }

 private:
  RplidarSource(std::unique_ptr<ByteStream> stream, std::unique_ptr<drivers::Rplidar> driver);

  std::unique_ptr<ByteStream> stream_;
  std::unique_ptr<drivers::Rplidar> driver_;  // after stream_: destroyed first
};

}  // namespace cyclops::apps

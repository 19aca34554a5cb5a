#include "rplidar_source.hpp"

#include <chrono>
#include <utility>

#include "cyclops/common/clock.hpp"
#include "cyclops/drivers/serial_port.hpp"

namespace cyclops::apps {

Result<std::unique_ptr<RplidarSource>> RplidarSource::Open(const std::string& path,
                                                           const drivers::RplidarConfig& config,
                                                           const Clock& clock, int baud_rate) {
  // Refuse a bad configuration before touching the port.
  if (Status valid = drivers::Validate(config); !valid.ok()) {
    return valid;
  }
  drivers::SerialOptions serial;
  serial.baud_rate = baud_rate;
  Result<std::unique_ptr<drivers::SerialPort>> port =
      drivers::SerialPort::Open(path, serial, &clock);
  if (!port.ok()) {
    return Status(port.status().code(), "lidar: " + port.status().message());
  }
  return Create(std::move(port).value(), config, clock);
}

Result<std::unique_ptr<RplidarSource>> RplidarSource::Create(std::unique_ptr<ByteStream> stream,
                                                             const drivers::RplidarConfig& config,
                                                             const Clock& clock) {
  Result<std::unique_ptr<drivers::Rplidar>> driver =
      drivers::Rplidar::Create(*stream, clock, config);
  if (!driver.ok()) {
    return driver.status();
  }
  return std::unique_ptr<RplidarSource>(
      new RplidarSource(std::move(stream), std::move(driver).value()));
}

RplidarSource::RplidarSource(std::unique_ptr<ByteStream> stream,
                             std::unique_ptr<drivers::Rplidar> driver)
    : stream_(std::move(stream)), driver_(std::move(driver)) {}

RplidarSource::~RplidarSource() {
  driver_->Shutdown();
}

std::vector<LidarRevolution> RplidarSource::Take() {
  driver_->Poll();
  std::vector<LidarRevolution> out;
  for (drivers::RplidarRevolution& r : driver_->TakeRevolutions()) {
    LidarRevolution revolution;
    revolution.angle_min_rad = r.angle_min_rad;
    revolution.angle_increment_rad = r.angle_increment_rad;
    revolution.ranges_m = std::move(r.ranges_m);
    revolution.stamp = r.stamp;
    out.push_back(std::move(revolution));
  }
  return out;
}

}  // namespace cyclops::apps

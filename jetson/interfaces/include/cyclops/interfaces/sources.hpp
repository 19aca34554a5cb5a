#pragma once

// What cyclops-truck reads its world through: a camera, a lidar and the platoon network. Each is
// a small interface so that the program runs the same on a truck (the OpenCV camera, the
// RPLidar driver, DDS), on a bench (recorded frames, no lidar, no network) and in tests.

#include <optional>
#include <variant>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/interfaces/image.hpp"
#include "cyclops/interfaces/messages.hpp"

namespace cyclops {

struct CameraFrame {
  Image image;
  TimePoint stamp{};
};

// What a camera has done since it opened.
struct CameraCounters {
  std::uint64_t captured = 0;   // frames read from the device or file
  std::uint64_t delivered = 0;  // handed to the program
  // Replaced by a newer frame before the program took them: the program runs slower than
  // the camera.
  std::uint64_t skipped = 0;
  // Frames the camera or its driver lost: capture intervals longer than 1.5 frame periods,
  // counted in whole periods.
  std::uint64_t dropped = 0;
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // The newest frame since the last call, nothing if none has come, or an error if the camera
  // is gone (the stack's camera timeout then stops the truck). Never waits for a frame.
  virtual Result<std::optional<CameraFrame>> Grab() = 0;
  virtual CameraCounters counters() const { return {}; }
};

// One lidar revolution: beam i at angle_min + i * increment (sensor frame), measured at
// `stamp` (one time for it, as for a camera frame).
struct LidarRevolution {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::vector<float> ranges_m;
  TimePoint stamp{};
};

class LidarSource {
 public:
  virtual ~LidarSource() = default;
  // The revolutions completed since the last call.
  virtual std::vector<LidarRevolution> Take() = 0;
};

using PlatoonMessage = std::variant<PlatoonState, CenterCommand>;

class PlatoonTransport {
 public:
  virtual ~PlatoonTransport() = default;
  virtual void Publish(const PlatoonState& state) = 0;
  // What has arrived since the last call.
  virtual std::vector<PlatoonMessage> Receive() = 0;
};

// No lidar fitted: nothing ever arrives, and the supervisor sees a lost lidar.
class NoLidar final : public LidarSource {
 public:
  std::vector<LidarRevolution> Take() override { return {}; }
};

// No platoon network: the truck hears no one. With `center`, it commands itself (a bench run of
// a leader without the control centre); a follower hears no predecessor and stays stopped.
class StandalonePlatoon final : public PlatoonTransport {
 public:
  StandalonePlatoon(const Clock& clock, std::optional<CenterCommand> center)
      : clock_(clock), center_(center) {}
  void Publish(const PlatoonState& /*state*/) override {}
  std::vector<PlatoonMessage> Receive() override {
    if (!center_) {
      return {};
    }
    center_->sequence += 1;
    center_->stamp = clock_.Now();
    return {*center_};
  }

 private:
  const Clock& clock_;
  std::optional<CenterCommand> center_;
};

}  // namespace cyclops

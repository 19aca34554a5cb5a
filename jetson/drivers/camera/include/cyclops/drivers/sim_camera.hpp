#pragma once

// The simulated front camera: the frames `cyclops-sim serve` renders for this truck, read from
// its Unix-domain stream socket in the format of cyclops/common/frame_wire.hpp. The truck
// program then runs against the simulator exactly as it runs against the real camera.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>

#include "cyclops/common/clock.hpp"
#include "cyclops/drivers/frame_mailbox.hpp"
#include "cyclops/interfaces/sources.hpp"

namespace cyclops::drivers {

// A reader thread takes frames as the simulator sends them, stamps each on `clock` when it has
// arrived (the simulator's capture time is on another clock) and keeps the newest, so that the
// program's loop never waits on the socket. `clock` is read from that thread: it must be
// thread-safe (SteadyClock).
//
// A frame of another size than the calibration's, a corrupt header or the simulator closing
// the stream ends the reading: Grab() reports it from then on, as the real camera reports an
// unplugged cable. `dropped` counts the jumps in the simulator's frame sequence.
class SimCamera final : public CameraSource {
 public:
  // The simulator may still be starting when the truck program does: a socket that does not
  // exist yet or refuses is retried for this long.
  static constexpr Duration kConnectTimeout = std::chrono::seconds(5);

  static Result<std::unique_ptr<SimCamera>> Open(const std::string& socket_path, int width_px,
                                                 int height_px, const Clock& clock,
                                                 Duration connect_timeout = kConnectTimeout);
  ~SimCamera() override;
  SimCamera(const SimCamera&) = delete;
  SimCamera& operator=(const SimCamera&) = delete;

  Result<std::optional<CameraFrame>> Grab() override;
  CameraCounters counters() const override;

 private:
  SimCamera(int fd, std::string name, int width_px, int height_px, const Clock& clock);
  void ReadLoop();
  // Fills `out` from the socket, in short polls so that a stop is seen within one. Not ok: the
  // stream ended or failed, or the camera is closing.
  Status ReadFully(std::span<std::uint8_t> out);
  // One frame, header and pixels, into the mailbox. Not ok: the reading ends.
  Status ReadFrame();

  int fd_;
  std::string name_;  // "camera sim:PATH", for messages
  int width_px_;
  int height_px_;
  const Clock& clock_;

  FrameMailbox mailbox_;
  std::optional<std::uint32_t> last_sequence_;  // of the last frame received
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: it starts once everything it uses exists
};

}  // namespace cyclops::drivers

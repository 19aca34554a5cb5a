#pragma once

// Replays a recording (recording.hpp) offline: every recorded input goes, at its recorded
// time, through a fresh TruckProgram whose firmware link answers with the recorded bytes, and
// every output the program produces is compared, byte for byte and time for time, with the
// recorded one. Perception and control run again for real; nothing recorded is reused as an
// output.

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <span>
#include <string>

#include "cyclops/common/byte_stream.hpp"
#include "cyclops/common/clock.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/truck/recording.hpp"
#include "cyclops/truck/truck_program.hpp"

namespace cyclops::truck {

struct ReplayReport {
  std::uint64_t inputs = 0;
  std::uint64_t outputs_compared = 0;
  std::uint64_t starts = 0;
  std::uint64_t frames = 0;
  std::uint64_t scans = 0;
  std::uint64_t control_steps = 0;
  // Every output reproduced exactly, none missing or extra.
  bool identical = true;
  // The first difference, when not identical: where, and what was recorded against replayed.
  std::string divergence;
  // The recording ended in a torn record (it is replayed up to there).
  bool truncated = false;
};

// Builds the program the recording came from, on the replay's link, clock and sink.
using ProgramFactory = std::function<Result<std::unique_ptr<TruckProgram>>(
    ByteStream& link, const Clock& clock, RecordSink* sink)>;

// What a replay shows as it goes (`cyclops-sim replay --mcap`): each frame and scan as the
// program took it, and the program after each of its control cycles.
class ReplayObserver {
 public:
  virtual ~ReplayObserver() = default;
  virtual void OnFrame(TimePoint stamp, const cv::Mat& frame, const TruckProgram& program) = 0;
  virtual void OnScan(TimePoint stamp, double angle_min_rad, double angle_increment_rad,
                      std::span<const float> ranges_m) = 0;
  virtual void OnControlStep(TimePoint at, const TruckProgram& program) = 0;
};

// An error for a recording that cannot be read or replayed (corrupt, no start, a factory
// failure); a divergence is a report with identical false.
Result<ReplayReport> Replay(RecordingReader& reader, const ProgramFactory& make_program,
                            ReplayObserver* observer = nullptr);

}  // namespace cyclops::truck

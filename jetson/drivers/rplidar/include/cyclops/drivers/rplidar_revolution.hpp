#pragma once

// Measurements into revolutions on a uniform grid in the robot's convention: counter-clockwise
// positive, 0 straight ahead. The RPLidar measures clockwise from its own 0 direction, which
// points wherever it was mounted; the original trucks have it turned half a turn (its -x axis
// forward), hence the default mounting yaw of pi. Portable: no I/O.

#include <cstddef>
#include <numbers>
#include <optional>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/drivers/rplidar_sequencer.hpp"

namespace cyclops::drivers {

struct RevolutionGrid {
  double angle_min_rad = -std::numbers::pi;                       // beam 0
  double angle_increment_rad = 0.225 * std::numbers::pi / 180.0;  // 1600 beams, the A3's 16 kHz
  // Where the device's 0 direction points, counter-clockwise from the robot's forward.
  double mounting_yaw_rad = std::numbers::pi;
  double min_range_m = 0.15;  // the A3's blind zone
  double max_range_m = 25.0;
};

// Refuses an increment outside (0, 10 degrees], ranges that are not 0 <= min < max, or
// non-finite values: the reason names the field.
Status Validate(const RevolutionGrid& grid);
// round(2 pi / increment).
std::size_t BeamCount(const RevolutionGrid& grid);
// A device angle (clockwise degrees from the device's 0) as a robot angle in [angle_min,
// angle_min + 2 pi).
double RobotAngleRad(const RevolutionGrid& grid, double device_angle_deg);

struct RplidarRevolution {
  // When it was complete: the arrival of the next one's first measurement. The simulator stamps
  // its revolutions so too (a start and one period), and the tracker's time steps and the
  // supervisor's age checks read them alike.
  TimePoint stamp{};
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  // Beam i at angle_min + i * increment; NaN for no return, or a range outside the limits.
  std::vector<float> ranges_m;
  std::size_t measurements = 0;  // that went into it
  std::size_t returns = 0;       // of those, with a range within the limits
};

// A measurement on its way onto the grid: robot angle and range (NaN: nothing).
struct GridSample {
  double angle_rad = 0.0;
  float range_m = 0.0F;
};

// Each beam takes the range of the sample nearest to it, if that sample lies within half a
// beam or half a sample spacing (whichever is larger) of the beam, NaN otherwise: the grid
// neither invents returns between samples across a gap nor blurs edges by interpolating.
// Sorts `samples` by angle.
std::vector<float> Resample(std::vector<GridSample>& samples, const RevolutionGrid& grid);

// Collects measurements between revolution boundaries. What comes before the first boundary
// after a Reset is a partial revolution and is dropped.
class RevolutionAssembler {
 public:
  explicit RevolutionAssembler(const RevolutionGrid& grid) : grid_(grid) {}

  // `stamp`: when the measurement's packet arrived. Returns the revolution that `m` completes.
  std::optional<RplidarRevolution> Add(const rplidar::Measurement& m, TimePoint stamp);
  void Reset();

 private:
  RevolutionGrid grid_;
  std::vector<GridSample> samples_;
  bool started_ = false;
  std::size_t returns_ = 0;
};

}  // namespace cyclops::drivers

#pragma once

// What a motor sweep found, for people and for the truck: the table of points, the fit and its
// quality, and the truck's parameter file.

#include <optional>
#include <string>

#include "cyclops/interfaces/truck_geometry.hpp"
#include "motor_map_fit.hpp"
#include "motor_sweep.hpp"

namespace cyclops::calibration {

// The speeds the platoon drives at, up to the platform's envelope, over which a map's
// predictions are judged.
inline constexpr double kJudgedMinMps = 0.3;
inline constexpr double kJudgedMaxMps = PlatoonLimits{}.envelope_speed_mps;

struct FitEvaluation {
  // The fit against the fitted points whose speed lies in the judged range.
  std::optional<SpeedError> vs_points;
  // How far off the firmware's map was: its speed at the pulse where the fit gives v.
  std::optional<SpeedError> firmware_map_vs_fit;
  // Known only in the simulator: the fit's speed at the pulse where the true map gives v ...
  std::optional<SpeedError> vs_truth;
  // ... and the true speed at the fit's inverse of v: what the firmware's feed-forward will
  // reach once it holds the fit.
  std::optional<SpeedError> feedforward_vs_truth;
};

// Empty fields where the report lacks what they need (no fit, no firmware map, no truth, a map
// that does not reach the range).
FitEvaluation Evaluate(const MotorSweepReport& report,
                       const std::optional<MotorMapCoefficients>& truth,
                       double min_mps = kJudgedMinMps, double max_mps = kJudgedMaxMps);

// One line per rung: the speed sent, the mean pulse and speed, spread, samples, fitted or why not.
std::string FormatPointTable(const MotorSweepReport& report);
// The fitted coefficients beside the firmware's (and the truth's, when known), the residual,
// R^2 and the evaluation.
std::string FormatFitReport(const MotorSweepReport& report, const FitEvaluation& evaluation,
                            const std::optional<MotorMapCoefficients>& truth,
                            const std::string& truth_label);

// The truck's firmware parameters as YAML, one `name: value` per parameter under the names
// `cyclops-link param set` takes: every parameter as read before the sweep, with the motor map
// replaced by the fit. Each value is the shortest text that reads back as the same float.
// `source` goes into the header comment.
std::string FormatParamFile(const MotorSweepReport& report, const std::string& source);

}  // namespace cyclops::calibration

#pragma once

// The motor-map sweep over the firmware link, as a non-blocking state machine driven by its
// caller's clock: the command-line tool steps it in real time against a serial port, the
// simulator bench and the tests in lock step against a simulated truck.
//
// The firmware maps its speed command to an ESC pulse through the map it holds (the inverse of
// f(p), paper eq. (5)). With the speed loop opened (K_F = 1, K_P = K_I = K_A = 0) the command
// is the reference itself, so each speed of the ladder holds one constant pulse, whatever that
// map is; the truck settles at the speed its real map gives that pulse. Telemetry carries both
// (esc_pulse_us, speed_mps), so each rung yields one (pulse, speed) point of the real map.
//
// Procedure: read every parameter; open the loop; arm; for each speed settle, then average
// over a window; stop and disarm; put back every parameter it changed (also after an error
// or Abort); fit f; with `apply` send the fitted a, b, c (acknowledged; the firmware accepts
// them only while disarmed); with `save` write them to the firmware's flash.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cyclops/comms/opencr_link.hpp"
#include "cyclops/comms/param_replies.hpp"
#include "motor_map_fit.hpp"

namespace cyclops::calibration {

struct MotorSweepConfig {
  std::vector<double> speeds_mps;  // the ladder, in the order driven
  double settle_s = 3.0;           // after each change of speed, before measuring
  double measure_s = 2.0;          // averaging window
  double steering_rad = 0.0;       // held throughout (a circle on a floor too small to go straight)
  // Slower than this the truck creeps at the edge of the ESC's dead band, where the quadratic
  // does not hold: such points are shown, not fitted.
  double min_speed_mps = 0.15;
  // A point whose mean speed differs between the two halves of its window by more than this
  // fraction had not settled.
  double max_drift = 0.03;
  bool apply = false;
  bool save = false;

  double request_timeout_s = 1.0;  // per parameter request, resent up to request_attempts
  int request_attempts = 3;
  double arm_timeout_s = 1.0;
  double stop_timeout_s = 10.0;  // coasting to a stop before letting go
  double stop_speed_mps = 0.02;
  double disarm_timeout_s = 2.0;     // the firmware disarms 500 ms after the last command
  double telemetry_timeout_s = 0.5;  // while driving
  double reconnect_timeout_s = 3.0;  // for the link to come back before restoring
};

struct SweepPoint {
  double target_mps = 0.0;  // the ladder's speed (the reference sent)
  double pulse_us = 0.0;    // mean ESC pulse over the window
  double pulse_min_us = 0.0;
  double pulse_max_us = 0.0;
  double speed_mps = 0.0;  // mean measured speed over the window
  double speed_sd_mps = 0.0;
  double drift_mps = 0.0;  // second half's mean minus the first half's
  std::size_t samples = 0;
  bool used = false;  // in the fit
  std::string note;   // why not, when not
};

struct ParamReading {
  float value = 0.0f;
  float min = 0.0f;
  float max = 0.0f;
};

struct MotorSweepReport {
  std::vector<SweepPoint> points;
  // Every parameter as read before the sweep changed any.
  std::map<cyclops_link_ParamId, ParamReading> params;
  std::optional<MotorMapCoefficients> firmware_map;  // the map in force before
  std::optional<MotorFit> fit;
  // Parameters the sweep changed and could not put back, with the value each should have.
  std::vector<std::pair<cyclops_link_ParamId, float>> unrestored;
  bool applied = false;
  bool saved = false;
  std::string error;  // empty when the sweep succeeded

  std::vector<MotorPoint> FittedPoints() const;
};

class MotorSweep {
 public:
  enum class Phase {
    kReadParams,
    kOpenLoop,
    kArm,
    kSettle,
    kMeasure,
    kStop,
    kDisarm,
    kRestore,
    kApply,
    kSave,
    kDone,
    kFailed,
  };

  // `link` must be connected when the sweep starts (its first Step); the caller keeps polling
  // it and hands every Telemetry to OnTelemetry (AttachTelemetry does that).
  MotorSweep(comms::OpencrLink& link, const Clock& clock, MotorSweepConfig config);

  void OnTelemetry(const cyclops_link_Telemetry& telemetry);
  // Advances the procedure; call after each link.Poll(). Never waits.
  void Step();
  // Stops driving, disarms and restores, then fails with `reason`. Ignored once restoring has
  // begun (it is what an abort would do) and while the fitted map is being sent (a few ms).
  void Abort(const std::string& reason);

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::kDone || phase_ == Phase::kFailed; }
  bool succeeded() const { return phase_ == Phase::kDone; }
  const MotorSweepReport& report() const { return report_; }
  // Lines for the operator since the last call (what it is doing, each point as measured).
  std::vector<std::string> TakeProgress();

 private:
  enum class Queue { kBusy, kDone, kFailed };
  enum class WriteKind { kOpenLoop, kRestore, kApply };
  struct ParamWrite {
    cyclops_link_ParamId id;
    float value;
    WriteKind kind;
  };
  struct Sample {
    double pulse_us;
    double speed_mps;
  };

  void Enter(Phase phase);
  void Fail(const std::string& reason);
  void Say(std::string line);
  bool LinkUp() const;
  std::string FirmwareState() const;
  double Elapsed(TimePoint now) const;
  // While restoring or sending: true once the link has been down for the reconnect timeout.
  bool LinkDownTooLong(TimePoint now);

  void StepRead(TimePoint now);
  void StepDrive(TimePoint now);
  void StepStop(TimePoint now);
  void StepDisarm(TimePoint now);
  void StepRestore(TimePoint now);
  void StepApply(TimePoint now);
  void StepSave(TimePoint now);
  void FinishPoint();
  void FitAndQueueApply();
  Queue Pump(TimePoint now);
  // Sends a request (through `send`) unless one is in flight, and collects its replies.
  template <class Send>
  comms::ParamReplies& Request(TimePoint now, double timeout_s, std::size_t expected, Send&& send);

  comms::OpencrLink& link_;
  const Clock& clock_;
  MotorSweepConfig config_;
  MotorSweepReport report_;
  Phase phase_ = Phase::kReadParams;
  TimePoint phase_since_{};
  bool started_ = false;
  std::deque<std::string> progress_;

  std::optional<cyclops_link_Telemetry> latest_;
  TimePoint latest_at_{};
  std::size_t rung_ = 0;
  std::vector<Sample> window_;

  // The request in flight (one at a time), resent up to config_.request_attempts times.
  std::optional<comms::ParamReplies> request_;
  int request_attempts_ = 0;
  std::optional<TimePoint> link_down_since_;
  std::deque<ParamWrite> writes_;
  std::string queue_error_;
  // What the sweep changed, with the value each had: restored in reverse order.
  std::vector<std::pair<cyclops_link_ParamId, float>> changed_;
};

const char* ToString(MotorSweep::Phase phase);

// Routes the link's telemetry to the sweep (the link holds one handler: this replaces any).
void AttachTelemetry(comms::OpencrLink& link, MotorSweep& sweep);

}  // namespace cyclops::calibration

#include "motor_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cyclops/common/clock.hpp"
#include "cyclops/comms/param_names.hpp"
#include "text_format.hpp"

namespace cyclops::calibration {
namespace {

using comms::ParamName;

constexpr auto kKf = cyclops_link_ParamId_PARAM_SPEED_KF;
constexpr auto kKp = cyclops_link_ParamId_PARAM_SPEED_KP;
constexpr auto kKi = cyclops_link_ParamId_PARAM_SPEED_KI_PER_S;
constexpr auto kKa = cyclops_link_ParamId_PARAM_SPEED_KA;
constexpr auto kMotorA = cyclops_link_ParamId_PARAM_MOTOR_A_MPS_PER_US2;
constexpr auto kMotorB = cyclops_link_ParamId_PARAM_MOTOR_B_MPS_PER_US;
constexpr auto kMotorC = cyclops_link_ParamId_PARAM_MOTOR_C_MPS;
constexpr auto kNeutral = cyclops_link_ParamId_PARAM_ESC_NEUTRAL_US;

// Fewer samples than this in a window is no average (50 Hz telemetry gives 100 in 2 s).
constexpr std::size_t kMinSamples = 5;
// The open loop holds one pulse per speed; a wider spread means something closes the loop.
constexpr double kSteadyPulseSpreadUs = 1.0;
// Drift below this is noise even at the lowest speeds.
constexpr double kDriftFloorMps = 0.005;

std::string Value(float v) {
  return FloatText(v);
}

const char* ModeName(cyclops_link_Mode mode) {
  const char* name = cyclops_link_Mode_name(mode);
  return name != nullptr ? name + 5 : "?";  // drop "MODE_"
}

const char* StatusName(cyclops_link_ParamStatus status) {
  const char* name = cyclops_link_ParamStatus_name(status);
  return name != nullptr ? name : "?";
}

// The firmware's own consistency rule for its map (params.cpp), in its single precision: the
// vertex (top speed) must lie above neutral, so that the rising branch covers every speed.
bool MapConsistent(float a, float b, float neutral_us) {
  return b > 0.0f && (a == 0.0f || -b / (2.0f * a) > neutral_us);
}

}  // namespace

const char* ToString(MotorSweep::Phase phase) {
  using Phase = MotorSweep::Phase;
  switch (phase) {
    case Phase::kReadParams:
      return "reading parameters";
    case Phase::kOpenLoop:
      return "opening the speed loop";
    case Phase::kArm:
      return "arming";
    case Phase::kSettle:
      return "settling";
    case Phase::kMeasure:
      return "measuring";
    case Phase::kStop:
      return "stopping";
    case Phase::kDisarm:
      return "disarming";
    case Phase::kRestore:
      return "restoring parameters";
    case Phase::kApply:
      return "sending the fitted map";
    case Phase::kSave:
      return "saving parameters";
    case Phase::kDone:
      return "done";
    case Phase::kFailed:
      return "failed";
  }
  return "unknown";
}

std::vector<MotorPoint> MotorSweepReport::FittedPoints() const {
  std::vector<MotorPoint> out;
  for (const SweepPoint& p : points) {
    if (p.used) {
      out.push_back({p.pulse_us, p.speed_mps});
    }
  }
  return out;
}

void AttachTelemetry(comms::OpencrLink& link, MotorSweep& sweep) {
  link.set_telemetry_handler(
      [&sweep](const comms::TelemetrySample& sample) { sweep.OnTelemetry(sample.message); });
}

MotorSweep::MotorSweep(comms::OpencrLink& link, const Clock& clock, MotorSweepConfig config)
    : link_(link), clock_(clock), config_(std::move(config)) {}

std::vector<std::string> MotorSweep::TakeProgress() {
  std::vector<std::string> out(progress_.begin(), progress_.end());
  progress_.clear();
  return out;
}

void MotorSweep::Say(std::string line) {
  progress_.push_back(std::move(line));
}

bool MotorSweep::LinkUp() const {
  return link_.state() == comms::LinkState::kConnected;
}

double MotorSweep::Elapsed(TimePoint now) const {
  return ToSeconds(now - phase_since_);
}

std::string MotorSweep::FirmwareState() const {
  if (!latest_) {
    return "no telemetry";
  }
  char text[96];
  std::snprintf(text, sizeof text, "mode %s, faults 0x%x, %.3f m/s, esc %u us",
                ModeName(latest_->mode), latest_->faults, static_cast<double>(latest_->speed_mps),
                latest_->esc_pulse_us);
  return text;
}

void MotorSweep::OnTelemetry(const cyclops_link_Telemetry& telemetry) {
  latest_ = telemetry;
  latest_at_ = clock_.Now();
  if (phase_ == Phase::kMeasure && telemetry.mode == cyclops_link_Mode_MODE_ARMED) {
    window_.push_back(
        {static_cast<double>(telemetry.esc_pulse_us), static_cast<double>(telemetry.speed_mps)});
  }
}

void MotorSweep::Enter(Phase phase) {
  phase_ = phase;
  phase_since_ = clock_.Now();
  switch (phase) {
    case Phase::kMeasure:
      window_.clear();
      break;
    case Phase::kStop:
      Say("stopping");
      break;
    case Phase::kDisarm:
      // No more commands: the firmware's watchdog cuts the throttle and disarms (500 ms).
      link_.ReleaseDrive();
      break;
    case Phase::kRestore:
      writes_.clear();
      request_.reset();
      request_attempts_ = 0;
      for (auto it = changed_.rbegin(); it != changed_.rend(); ++it) {
        writes_.push_back({it->first, it->second, WriteKind::kRestore});
      }
      break;
    default:
      break;
  }
}

void MotorSweep::Fail(const std::string& reason) {
  Say("error: " + reason);
  const bool first = report_.error.empty();
  if (first) {
    report_.error = reason;
  }
  switch (phase_) {
    case Phase::kReadParams:
    case Phase::kOpenLoop:
      Enter(changed_.empty() ? Phase::kFailed : Phase::kRestore);
      return;
    case Phase::kArm:
    case Phase::kSettle:
    case Phase::kMeasure:
      Enter(Phase::kStop);
      return;
    case Phase::kStop:
      Enter(Phase::kDisarm);
      return;
    case Phase::kDisarm:
      // The gains change while armed too: restore them even if the firmware did not disarm.
      Enter(Phase::kRestore);
      return;
    case Phase::kRestore:
      report_.unrestored.assign(changed_.rbegin(), changed_.rend());
      if (!first) {
        report_.error += "; then restoring failed: " + reason;
      }
      Enter(Phase::kFailed);
      return;
    case Phase::kApply:
    case Phase::kSave:
    case Phase::kDone:
    case Phase::kFailed:
      Enter(Phase::kFailed);
      return;
  }
}

void MotorSweep::Abort(const std::string& reason) {
  if (finished() || phase_ == Phase::kRestore || phase_ == Phase::kApply ||
      phase_ == Phase::kSave) {
    return;
  }
  Fail(reason);
}

void MotorSweep::Step() {
  const TimePoint now = clock_.Now();
  if (!started_) {
    started_ = true;
    phase_since_ = now;
    if (config_.speeds_mps.empty()) {
      Fail("no speeds to sweep");
      return;
    }
    if (!LinkUp()) {
      Fail(std::string("the link is ") + comms::ToString(link_.state()) +
           (link_.status_message().empty() ? "" : ": " + link_.status_message()));
      return;
    }
    Say("reading the firmware's parameters");
  }
  switch (phase_) {
    case Phase::kReadParams:
      StepRead(now);
      return;
    case Phase::kOpenLoop:
      switch (Pump(now)) {
        case Queue::kBusy:
          return;
        case Queue::kFailed:
          Fail(queue_error_);
          return;
        case Queue::kDone:
          link_.SetDriveSetpoint(static_cast<float>(config_.speeds_mps.front()),
                                 static_cast<float>(config_.steering_rad));
          if (!link_.Arm()) {
            Fail("cannot arm: the link is " + std::string(comms::ToString(link_.state())));
            return;
          }
          Say("arming");
          Enter(Phase::kArm);
          return;
      }
      return;
    case Phase::kArm:
    case Phase::kSettle:
    case Phase::kMeasure:
      StepDrive(now);
      return;
    case Phase::kStop:
      StepStop(now);
      return;
    case Phase::kDisarm:
      StepDisarm(now);
      return;
    case Phase::kRestore:
      StepRestore(now);
      return;
    case Phase::kApply:
      StepApply(now);
      return;
    case Phase::kSave:
      StepSave(now);
      return;
    case Phase::kDone:
    case Phase::kFailed:
      return;
  }
}

template <class Send>
comms::ParamReplies& MotorSweep::Request(TimePoint now, double timeout_s, std::size_t expected,
                                         Send&& send) {
  if (!request_) {
    request_.emplace(send(), now, timeout_s, expected);
    ++request_attempts_;
  }
  request_->Collect(link_);
  return *request_;
}

void MotorSweep::StepRead(TimePoint now) {
  const std::size_t expected = comms::AllParamIds().size();
  const comms::ParamReplies& replies = Request(now, 2.0 * config_.request_timeout_s, expected,
                                               [&] { return link_.RequestAllParams(); });
  for (const cyclops_link_ParamValue& v : replies.values()) {
    if (v.status == cyclops_link_ParamStatus_PARAM_STATUS_OK) {
      report_.params[v.id] = {v.value, v.min, v.max};
    }
  }
  if (report_.params.size() < expected) {
    if (replies.Expired(now)) {
      if (request_attempts_ >= config_.request_attempts) {
        Fail("the firmware answered " + std::to_string(report_.params.size()) + " of " +
             std::to_string(expected) + " parameters");
      }
      request_.reset();
    }
    return;
  }
  request_.reset();
  request_attempts_ = 0;
  const auto value = [&](cyclops_link_ParamId id) {
    return static_cast<double>(report_.params.at(id).value);
  };
  report_.firmware_map = MotorMapCoefficients{value(kMotorA), value(kMotorB), value(kMotorC)};
  if (latest_ && (latest_->mode == cyclops_link_Mode_MODE_ARMED ||
                  latest_->mode == cyclops_link_Mode_MODE_FAILSAFE)) {
    Fail("the firmware is driving (" + FirmwareState() + "); nothing was changed");
    return;
  }
  if (latest_ && latest_->mode == cyclops_link_Mode_MODE_ESTOP) {
    Fail("the firmware's e-stop is latched: clear it first (cyclops-link clear-estop)");
    return;
  }
  // The open loop: command = K_F v_r exactly, so the pulse is the held map's inverse of v_r.
  std::string opened;
  for (const auto& [id, target] :
       {std::pair{kKf, 1.0f}, std::pair{kKp, 0.0f}, std::pair{kKi, 0.0f}, std::pair{kKa, 0.0f}}) {
    const float before = report_.params.at(id).value;
    if (before != target) {
      writes_.push_back({id, target, WriteKind::kOpenLoop});
      opened += (opened.empty() ? "" : ", ") + ParamName(id) + " " + Value(before) + " -> " +
                Value(target);
    }
  }
  Say(opened.empty() ? "the speed loop is already open" : "opening the speed loop: " + opened);
  Enter(Phase::kOpenLoop);
}

void MotorSweep::StepDrive(TimePoint now) {
  if (!LinkUp()) {
    Fail(std::string("the link is ") + comms::ToString(link_.state()) + ": " +
         link_.status_message());
    return;
  }
  const double since_s = ToSeconds(now - (latest_ ? latest_at_ : phase_since_));
  if ((latest_ || phase_ != Phase::kArm) && since_s > config_.telemetry_timeout_s) {
    Fail(StrPrintf("no telemetry for %.2f s", since_s));
    return;
  }
  if (!latest_ && Elapsed(now) > config_.telemetry_timeout_s) {
    Fail("no telemetry reaches the sweep (is it attached to the link?)");
    return;
  }
  if (phase_ == Phase::kArm) {
    if (latest_ && latest_->mode == cyclops_link_Mode_MODE_ARMED) {
      Say("armed");
      Enter(Phase::kSettle);
    } else if (Elapsed(now) > config_.arm_timeout_s) {
      Fail(StrPrintf("the firmware did not arm within %.1f s", config_.arm_timeout_s) + " (" +
           FirmwareState() + ")");
      return;
    }
  } else if (!latest_ || latest_->mode != cyclops_link_Mode_MODE_ARMED) {
    Fail("the firmware left ARMED (" + FirmwareState() + ")");
    return;
  } else if (phase_ == Phase::kSettle && Elapsed(now) >= config_.settle_s) {
    Enter(Phase::kMeasure);
  } else if (phase_ == Phase::kMeasure && Elapsed(now) >= config_.measure_s) {
    FinishPoint();
    ++rung_;
    if (rung_ == config_.speeds_mps.size()) {
      Enter(Phase::kStop);
      StepStop(now);
      return;
    }
    Enter(Phase::kSettle);
  }
  link_.SetDriveSetpoint(static_cast<float>(config_.speeds_mps[rung_]),
                         static_cast<float>(config_.steering_rad));
}

void MotorSweep::FinishPoint() {
  SweepPoint p;
  p.target_mps = config_.speeds_mps[rung_];
  p.samples = window_.size();
  const double neutral_us = static_cast<double>(report_.params.at(kNeutral).value);
  if (!window_.empty()) {
    double pulse_sum = 0.0;
    double speed_sum = 0.0;
    double first_sum = 0.0;
    p.pulse_min_us = window_.front().pulse_us;
    p.pulse_max_us = window_.front().pulse_us;
    const std::size_t half = window_.size() / 2;
    for (std::size_t i = 0; i < window_.size(); ++i) {
      pulse_sum += window_[i].pulse_us;
      speed_sum += window_[i].speed_mps;
      first_sum += i < half ? window_[i].speed_mps : 0.0;
      p.pulse_min_us = std::min(p.pulse_min_us, window_[i].pulse_us);
      p.pulse_max_us = std::max(p.pulse_max_us, window_[i].pulse_us);
    }
    const auto n = static_cast<double>(window_.size());
    p.pulse_us = pulse_sum / n;
    p.speed_mps = speed_sum / n;
    double square_sum = 0.0;
    for (const Sample& s : window_) {
      square_sum += (s.speed_mps - p.speed_mps) * (s.speed_mps - p.speed_mps);
    }
    p.speed_sd_mps = std::sqrt(square_sum / n);
    if (half > 0) {
      const double first_mps = first_sum / static_cast<double>(half);
      const double second_mps =
          (speed_sum - first_sum) / static_cast<double>(window_.size() - half);
      p.drift_mps = second_mps - first_mps;
    }
  }
  if (p.samples < kMinSamples) {
    p.note = "too few samples";
  } else if (p.pulse_us <= neutral_us + 0.5) {
    p.note = "pulse at neutral";
  } else if (p.pulse_max_us - p.pulse_min_us > kSteadyPulseSpreadUs) {
    p.note = "pulse not steady: is the loop open?";
  } else if (p.speed_mps < config_.min_speed_mps) {
    p.note = StrPrintf("dead band (below %.2f m/s)", config_.min_speed_mps);
  } else if (std::abs(p.drift_mps) > std::max(kDriftFloorMps, config_.max_drift * p.speed_mps)) {
    p.note = StrPrintf("not settled (drift %+.3f m/s)", p.drift_mps);
  } else {
    p.used = true;
  }
  char line[160];
  std::snprintf(line, sizeof line,
                "point %zu/%zu: ref %.3f m/s -> esc %.1f us, %.4f m/s (sd %.4f, %zu samples)%s%s",
                rung_ + 1, config_.speeds_mps.size(), p.target_mps, p.pulse_us, p.speed_mps,
                p.speed_sd_mps, p.samples, p.used ? "" : ": not fitted, ", p.note.c_str());
  Say(line);
  report_.points.push_back(std::move(p));
}

void MotorSweep::StepStop(TimePoint now) {
  const double neutral_us = static_cast<double>(report_.params.at(kNeutral).value);
  if (!LinkUp()) {
    Enter(Phase::kDisarm);
    return;
  }
  link_.SetDriveSetpoint(0.0f, static_cast<float>(config_.steering_rad));
  const bool stopped = latest_ && latest_->speed_mps < static_cast<float>(config_.stop_speed_mps) &&
                       static_cast<double>(latest_->esc_pulse_us) <= neutral_us;
  if (stopped) {
    Enter(Phase::kDisarm);
  } else if (Elapsed(now) > config_.stop_timeout_s) {
    Say(StrPrintf("still rolling after %.0f s: letting the firmware's watchdog take over",
                  config_.stop_timeout_s));
    Enter(Phase::kDisarm);
  }
}

void MotorSweep::StepDisarm(TimePoint now) {
  const bool fresh = latest_ && latest_at_ > phase_since_;
  const bool disarmed = fresh && (latest_->mode == cyclops_link_Mode_MODE_DISARMED ||
                                  latest_->mode == cyclops_link_Mode_MODE_BOOT);
  if (LinkUp() && disarmed) {
    Say("disarmed");
    Enter(Phase::kRestore);
    return;
  }
  const double limit_s = config_.disarm_timeout_s + (LinkUp() ? 0.0 : config_.reconnect_timeout_s);
  if (Elapsed(now) > limit_s) {
    Fail(StrPrintf("the firmware did not disarm within %.1f s", limit_s) + " (" + FirmwareState() +
         ")");
  }
}

bool MotorSweep::LinkDownTooLong(TimePoint now) {
  if (LinkUp()) {
    link_down_since_.reset();
    return false;
  }
  if (!link_down_since_) {
    link_down_since_ = now;
  }
  return ToSeconds(now - *link_down_since_) > config_.reconnect_timeout_s;
}

void MotorSweep::StepRestore(TimePoint now) {
  if (LinkDownTooLong(now)) {
    Fail(std::string("the link is ") + comms::ToString(link_.state()) + ": " +
         link_.status_message());
    return;
  }
  switch (Pump(now)) {
    case Queue::kBusy:
      return;
    case Queue::kFailed:
      Fail(queue_error_);
      return;
    case Queue::kDone:
      break;
  }
  Say("parameters restored");
  if (!report_.error.empty()) {
    Enter(Phase::kFailed);
    return;
  }
  FitAndQueueApply();
}

void MotorSweep::FitAndQueueApply() {
  const std::vector<MotorPoint> points = report_.FittedPoints();
  Result<MotorFit> fit = FitMotorMap(points);
  if (!fit.ok()) {
    Fail(fit.status().message() + " (" + std::to_string(points.size()) + " of " +
         std::to_string(report_.points.size()) + " points usable)");
    return;
  }
  report_.fit = *fit;
  char line[160];
  std::snprintf(line, sizeof line, "fit: a %.6e, b %.6f, c %.4f; rms %.4f m/s, R^2 %.6f",
                fit->map.a_mps_per_us2, fit->map.b_mps_per_us, fit->map.c_mps, fit->rms_mps,
                fit->r2);
  Say(line);
  if (!config_.apply) {
    Enter(Phase::kDone);
    return;
  }
  const float a = static_cast<float>(fit->map.a_mps_per_us2);
  const float b = static_cast<float>(fit->map.b_mps_per_us);
  const float c = static_cast<float>(fit->map.c_mps);
  for (const auto& [id, v] :
       {std::pair{kMotorA, a}, std::pair{kMotorB, b}, std::pair{kMotorC, c}}) {
    const ParamReading& range = report_.params.at(id);
    if (!(v >= range.min && v <= range.max)) {
      Fail("the fitted map cannot be sent: " + ParamName(id) + " = " + Value(v) +
           " is outside the firmware's range [" + Value(range.min) + ", " + Value(range.max) + "]");
      return;
    }
  }
  const float neutral_us = report_.params.at(kNeutral).value;
  if (!MapConsistent(a, b, neutral_us)) {
    Fail("the fitted map cannot be sent: it does not rise through the ESC's forward range (b " +
         Value(b) + ", vertex at or below neutral " + Value(neutral_us) + " us)");
    return;
  }
  // One coefficient at a time, each step consistent: if a new a with the old b is not, a new
  // b with the old a is (the two products of the conditions cannot both fail).
  const float old_b = report_.params.at(kMotorB).value;
  if (MapConsistent(a, old_b, neutral_us)) {
    writes_ = {{kMotorA, a, WriteKind::kApply}, {kMotorB, b, WriteKind::kApply}};
  } else {
    writes_ = {{kMotorB, b, WriteKind::kApply}, {kMotorA, a, WriteKind::kApply}};
  }
  writes_.push_back({kMotorC, c, WriteKind::kApply});
  Enter(Phase::kApply);
}

void MotorSweep::StepApply(TimePoint now) {
  if (LinkDownTooLong(now)) {
    Fail("sending the fitted map: the link is " + std::string(comms::ToString(link_.state())));
    return;
  }
  switch (Pump(now)) {
    case Queue::kBusy:
      return;
    case Queue::kFailed:
      Fail("sending the fitted map: " + queue_error_ +
           " (the firmware may hold part of it: check with cyclops-link param list)");
      return;
    case Queue::kDone:
      break;
  }
  report_.applied = true;
  Say("the firmware holds the fitted map");
  Enter(config_.save ? Phase::kSave : Phase::kDone);
}

void MotorSweep::StepSave(TimePoint now) {
  if (LinkDownTooLong(now)) {
    Fail("saving: the link is " + std::string(comms::ToString(link_.state())));
    return;
  }
  const comms::ParamReplies& replies =
      Request(now, config_.request_timeout_s, 1, [&] { return link_.SaveParams(false); });
  for (const cyclops_link_ParamValue& v : replies.values()) {
    if (v.status != cyclops_link_ParamStatus_PARAM_STATUS_OK) {
      Fail(std::string("the firmware did not save its parameters: ") + StatusName(v.status));
      return;
    }
    report_.saved = true;
    Say("parameters saved in the firmware's store");
    Enter(Phase::kDone);
    return;
  }
  if (replies.Expired(now)) {
    if (request_attempts_ >= config_.request_attempts) {
      Fail("no answer from the firmware to ParamSave");
      return;
    }
    request_.reset();
  }
}

MotorSweep::Queue MotorSweep::Pump(TimePoint now) {
  if (request_) {
    const ParamWrite& w = writes_.front();
    // A late answer to an earlier attempt carries that attempt's id: never taken here.
    request_->Collect(link_);
    for (const cyclops_link_ParamValue& v : request_->values()) {
      if (v.status != cyclops_link_ParamStatus_PARAM_STATUS_OK) {
        queue_error_ = "the firmware refused " + ParamName(w.id) + " = " + Value(w.value) + ": " +
                       StatusName(v.status);
        return Queue::kFailed;
      }
      if (v.value != w.value) {
        queue_error_ = "the firmware holds " + ParamName(w.id) + " = " + Value(v.value) +
                       " after setting " + Value(w.value);
        return Queue::kFailed;
      }
      if (w.kind == WriteKind::kRestore) {
        std::erase_if(changed_, [&](const auto& c) { return c.first == w.id; });
      }
      writes_.pop_front();
      request_.reset();
      request_attempts_ = 0;
      break;
    }
    if (request_ && request_->Expired(now)) {
      if (request_attempts_ >= config_.request_attempts) {
        queue_error_ = "no answer from the firmware to " + ParamName(w.id) + " = " +
                       Value(w.value) + " after " + std::to_string(request_attempts_) + " attempts";
        return Queue::kFailed;
      }
      request_.reset();  // resent below: a ParamSet may be repeated
    }
  }
  if (request_) {
    return Queue::kBusy;
  }
  if (writes_.empty()) {
    return Queue::kDone;
  }
  if (!LinkUp()) {
    return Queue::kBusy;
  }
  const ParamWrite& w = writes_.front();
  const bool recorded =
      std::any_of(changed_.begin(), changed_.end(), [&](const auto& c) { return c.first == w.id; });
  if (w.kind == WriteKind::kOpenLoop && !recorded) {
    // Recorded before the answer: a write whose answer is lost may still have taken effect.
    changed_.emplace_back(w.id, report_.params.at(w.id).value);
  }
  Request(now, config_.request_timeout_s, 1, [&] { return link_.SetParam(w.id, w.value); });
  return Queue::kBusy;
}

}  // namespace cyclops::calibration

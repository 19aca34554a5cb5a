#include "center_service.hpp"

#include <chrono>
#include <cmath>

#include "cyclops/comms/platoon/wire.hpp"

namespace cyclops::apps {
namespace {

using comms::platoon::ModeFromWire;
using comms::platoon::TruckName;

Duration SecondsToDuration(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

// Unknown (NaN on the wire) is null, not a number that looks measured.
nlohmann::json Optional(double wire) {
  return std::isnan(wire) ? nlohmann::json(nullptr) : nlohmann::json(wire);
}

const char* ModeName(std::uint8_t mode) {
  const auto m = ModeFromWire(mode);
  return m.ok() ? ToString(*m) : "UNKNOWN";
}

}  // namespace

CenterService::CenterService(const CenterConfig& config, comms::platoon::PlatoonNode& node,
                             std::shared_ptr<const comms::platoon::PlatoonCredentials> credentials)
    : config_(config),
      node_(node),
      credentials_(std::move(credentials)),
      speed_mps_(config.speed_mps),
      gap_m_(config.gap_m) {}

Status CenterService::SetTargets(double speed_mps, double gap_m) {
  if (!std::isfinite(speed_mps) || speed_mps < 0.0 || speed_mps > config_.max_speed_mps) {
    return {StatusCode::kInvalidArgument, "speed_mps: " + std::to_string(speed_mps) +
                                              " is outside 0.." +
                                              std::to_string(config_.max_speed_mps)};
  }
  if (!std::isfinite(gap_m) || gap_m < config_.min_gap_m || gap_m > config_.max_gap_m) {
    return {StatusCode::kInvalidArgument, "gap_m: " + std::to_string(gap_m) + " is outside " +
                                              std::to_string(config_.min_gap_m) + ".." +
                                              std::to_string(config_.max_gap_m)};
  }
  const std::lock_guard lock(mutex_);
  speed_mps_ = speed_mps;
  gap_m_ = gap_m;
  next_publish_.reset();  // now, not at the next period
  return Status::Ok();
}

void CenterService::EmergencyStop() {
  const std::lock_guard lock(mutex_);
  estop_ = true;
  clear_until_.reset();
  clear_requested_ = false;
  next_publish_.reset();
}

void CenterService::Clear() {
  const std::lock_guard lock(mutex_);
  estop_ = false;
  clear_requested_ = true;
  next_publish_.reset();
}

CenterService::Targets CenterService::targets() const {
  const std::lock_guard lock(mutex_);
  return {speed_mps_, gap_m_};
}

std::vector<std::string> CenterService::Tick(TimePoint now, std::int64_t wall_ns) {
  const std::lock_guard lock(mutex_);
  std::vector<std::string> texts;
  if (clear_requested_) {
    clear_until_ = now + SecondsToDuration(config_.clear_for_s);
    clear_requested_ = false;
  }
  if (!next_publish_ || now >= *next_publish_) {
    next_publish_ = now + SecondsToDuration(1.0 / config_.rate_hz);
    CenterCommand c;
    c.sequence = ++sequence_;
    c.target_speed_mps = speed_mps_;
    c.target_gap_m = gap_m_;
    c.emergency_stop = estop_;
    c.clear_emergency_stop = clear_until_ && now < *clear_until_;
    (void)node_.Write(comms::platoon::ToWire(c, config_.issuer, wall_ns));
    if (viewer_ != nullptr) {
      viewer_->OnCommand(c, wall_ns);
    }
  }
  for (const auto& r : node_.TakeStates()) {
    if (credentials_ && !comms::platoon::Authentic(*credentials_, r.data)) {
      ++unauthenticated_;
      continue;
    }
    if (peers_.Update(r.data, r.source_ns, wall_ns, now) && viewer_ != nullptr) {
      // Only a state the stack itself would take (a known mode, finite numbers) is shown.
      if (const auto state = comms::platoon::FromWire(r.data, now); state.ok()) {
        viewer_->OnState(*state, r.source_ns);
      }
    }
  }
  for (const auto& r : node_.TakeEvents()) {
    const auto& e = r.data;
    if (credentials_ && !comms::platoon::Authentic(*credentials_, e)) {
      ++unauthenticated_;
      continue;
    }
    texts.push_back(comms::platoon::WireString(e.text, sizeof e.text));
    events_.push_back({{"truck", TruckName(e.truck_id)},
                       {"truck_id", e.truck_id},
                       {"stamp_ns", e.stamp_ns},
                       {"mode", ModeName(e.mode)},
                       {"previous_mode", ModeName(e.previous_mode)},
                       {"cause", FaultNames(e.cause)},
                       {"text", texts.back()}});
    ++events_total_;
    if (events_.size() > kEventsKept) {
      events_.pop_front();
    }
    if (viewer_ != nullptr) {
      viewer_->OnEvent(e);
    }
  }
  if (viewer_ != nullptr) {
    ShowViewerTopics(now, wall_ns);
  }
  return texts;
}

void CenterService::ShowTo(CenterViewer* viewer, double status_hz) {
  const std::lock_guard lock(mutex_);
  viewer_ = viewer;
  status_hz_ = status_hz;
  next_status_.reset();
}

void CenterService::ShowViewerTopics(TimePoint now, std::int64_t wall_ns) {
  const auto poses = node_.TakePoses();
  for (const auto& r : poses) {
    viewer_->OnPose(r.data);
  }
  if (!poses.empty()) {
    viewer_->WriteScene(wall_ns);
  }
  for (const auto& r : node_.TakePreviews()) {
    viewer_->OnPreview(r.data);
  }
  if (next_status_ && now < *next_status_) {
    return;
  }
  next_status_ = now + SecondsToDuration(1.0 / status_hz_);
  comms::viewer::CenterStatusRecord status;
  status.target_speed_mps = speed_mps_;
  status.target_gap_m = gap_m_;
  status.emergency_stop = estop_;
  status.authenticated = credentials_ != nullptr;
  status.unauthenticated_states = unauthenticated_;
  for (const auto& p : peers_.View(now, SecondsToDuration(config_.stale_after_s))) {
    status.trucks.push_back({TruckName(p.truck_id), p.truck_id, p.age_s, p.stale,
                             static_cast<double>(p.record.latency_ns) * 1e-6, p.record.samples,
                             p.record.missing});
  }
  viewer_->OnStatus(status, wall_ns);
}

nlohmann::json CenterService::Snapshot(TimePoint now) const {
  const std::lock_guard lock(mutex_);
  nlohmann::json trucks = nlohmann::json::array();
  for (const auto& p : peers_.View(now, SecondsToDuration(config_.stale_after_s))) {
    const auto& s = p.record.state;
    trucks.push_back({{"name", TruckName(p.truck_id)},
                      {"truck_id", p.truck_id},
                      {"mode", ModeName(s.mode)},
                      {"faults", FaultNames(s.faults)},
                      {"cause", FaultNames(s.cause)},
                      {"speed_mps", s.speed_mps},
                      {"reference_mps", s.reference_mps},
                      {"gap_m", s.gap_m},
                      {"gap_reference_m", s.gap_reference_m},
                      {"lane_offset_m", Optional(s.lane_offset_m)},
                      {"lane_keeping_error_m", Optional(s.lane_keeping_error_m)},
                      {"target_speed_mps", s.target_speed_mps},
                      {"target_gap_m", s.target_gap_m},
                      {"stop_platoon", s.stop_platoon},
                      {"age_s", p.age_s},
                      {"stale", p.stale},
                      {"latency_ms", static_cast<double>(p.record.latency_ns) * 1e-6},
                      {"samples", p.record.samples},
                      {"missing", p.record.missing}});
  }
  const comms::platoon::Matched m = node_.matched();
  return {{"targets", {{"speed_mps", speed_mps_}, {"gap_m", gap_m_}}},
          {"emergency_stop", estop_},
          {"commands_sent", sequence_},
          {"command_readers", m.command_readers},
          {"trucks", trucks},
          {"events", events_},
          {"events_total", events_total_},
          {"authenticated", credentials_ != nullptr},
          {"unauthenticated_states", unauthenticated_}};
}

}  // namespace cyclops::apps

#include "cyclops/comms/platoon/wire.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>

namespace cyclops::comms::platoon {
namespace {

constexpr std::uint8_t kModeCount = 4;
// What the wire carries for a value a truck does not know (platoon.idl).
constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

std::optional<double> Known(double wire) {
  return std::isnan(wire) ? std::nullopt : std::optional(wire);
}

Status NotFinite(const char* what, const char* field) {
  return {StatusCode::kInvalidArgument, std::string(what) + ": " + field + " is not finite"};
}

template <std::size_t N>
void CopyString(char (&out)[N], std::string_view text) {
  const std::size_t n = std::min(text.size(), N - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

}  // namespace

std::string TruckName(std::uint32_t truck_id) {
  return truck_id == 0 ? "LV" : "FV" + std::to_string(truck_id);
}

std::string WireString(const char* chars, std::size_t capacity) {
  const auto* end = static_cast<const char*>(std::memchr(chars, '\0', capacity));
  return {chars, end != nullptr ? static_cast<std::size_t>(end - chars) : capacity};
}

Result<Mode> ModeFromWire(std::uint8_t mode) {
  if (mode >= kModeCount) {
    return Status{StatusCode::kInvalidArgument, "mode " + std::to_string(mode) + " is unknown"};
  }
  return static_cast<Mode>(mode);
}

WireState ToWire(const PlatoonState& state, std::int64_t stamp_ns) {
  WireState w{};
  w.truck_id = state.truck_id;
  w.sequence_number = state.sequence;
  w.stamp_ns = stamp_ns;
  w.mode = static_cast<std::uint8_t>(state.mode);
  w.faults = state.faults;
  w.cause = state.cause;
  w.speed_mps = state.speed_mps;
  w.reference_mps = state.reference_mps;
  w.gap_m = state.gap_m;
  w.gap_reference_m = state.gap_reference_m;
  w.lane_offset_m = state.lane_offset_m.value_or(kUnknown);
  w.lane_keeping_error_m = state.lane_keeping_error_m.value_or(kUnknown);
  w.target_speed_mps = state.target_speed_mps;
  w.target_gap_m = state.target_gap_m;
  w.path_curvature_per_m = state.path_curvature_per_m;
  w.stop_platoon = state.stop_platoon;
  return w;
}

Result<PlatoonState> FromWire(const WireState& w, TimePoint local_stamp) {
  const auto mode = ModeFromWire(w.mode);
  if (!mode.ok()) {
    return Status{StatusCode::kInvalidArgument, "truck state: " + mode.status().message()};
  }
  const std::initializer_list<std::pair<const char*, double>> numbers = {
      {"speed_mps", w.speed_mps},
      {"reference_mps", w.reference_mps},
      {"gap_m", w.gap_m},
      {"gap_reference_m", w.gap_reference_m},
      {"target_speed_mps", w.target_speed_mps},
      {"target_gap_m", w.target_gap_m},
      {"path_curvature_per_m", w.path_curvature_per_m}};
  for (const auto& [field, value] : numbers) {
    if (!std::isfinite(value)) {
      return NotFinite("truck state", field);
    }
  }
  // These two may be unknown (NaN), never infinite.
  for (const auto& [field, value] : {std::pair{"lane_offset_m", w.lane_offset_m},
                                     std::pair{"lane_keeping_error_m", w.lane_keeping_error_m}}) {
    if (std::isinf(value)) {
      return NotFinite("truck state", field);
    }
  }
  PlatoonState s;
  s.truck_id = w.truck_id;
  s.sequence = w.sequence_number;
  s.stamp = local_stamp;
  s.mode = *mode;
  s.faults = w.faults;
  s.cause = w.cause;
  s.speed_mps = w.speed_mps;
  s.reference_mps = w.reference_mps;
  s.gap_m = w.gap_m;
  s.gap_reference_m = w.gap_reference_m;
  s.lane_offset_m = Known(w.lane_offset_m);
  s.lane_keeping_error_m = Known(w.lane_keeping_error_m);
  s.target_speed_mps = w.target_speed_mps;
  s.target_gap_m = w.target_gap_m;
  s.path_curvature_per_m = w.path_curvature_per_m;
  s.stop_platoon = w.stop_platoon;
  return s;
}

WireCommand ToWire(const CenterCommand& command, std::string_view issuer, std::int64_t stamp_ns) {
  WireCommand w{};
  w.sequence_number = command.sequence;
  w.stamp_ns = stamp_ns;
  w.target_speed_mps = command.target_speed_mps;
  w.target_gap_m = command.target_gap_m;
  w.emergency_stop = command.emergency_stop;
  w.clear_emergency_stop = command.clear_emergency_stop;
  CopyString(w.issuer, issuer);
  return w;
}

Result<CenterCommand> FromWire(const WireCommand& w, std::uint32_t local_sequence,
                               TimePoint local_stamp) {
  if (!std::isfinite(w.target_speed_mps)) {
    return NotFinite("platoon command", "target_speed_mps");
  }
  if (!std::isfinite(w.target_gap_m)) {
    return NotFinite("platoon command", "target_gap_m");
  }
  if (w.target_speed_mps < 0.0 || w.target_gap_m <= 0.0) {
    return Status{StatusCode::kInvalidArgument,
                  "platoon command: a target speed below 0 or a gap not above 0"};
  }
  CenterCommand c;
  c.sequence = local_sequence;
  c.stamp = local_stamp;
  c.target_speed_mps = w.target_speed_mps;
  c.target_gap_m = w.target_gap_m;
  c.emergency_stop = w.emergency_stop;
  c.clear_emergency_stop = w.clear_emergency_stop;
  return c;
}

WireEvent ModeChangeEvent(std::uint32_t truck_id, std::uint32_t sequence, std::int64_t stamp_ns,
                          Mode from, const PlatoonState& now) {
  WireEvent e{};
  e.truck_id = truck_id;
  e.sequence_number = sequence;
  e.stamp_ns = stamp_ns;
  e.mode = static_cast<std::uint8_t>(now.mode);
  e.previous_mode = static_cast<std::uint8_t>(from);
  e.faults = now.faults;
  e.cause = now.cause;
  // From a mode to itself: the truck's first state, which says where it starts.
  CopyString(e.text, ModeChangeText(TruckName(truck_id), from, now.mode, now.cause));
  return e;
}

}  // namespace cyclops::comms::platoon

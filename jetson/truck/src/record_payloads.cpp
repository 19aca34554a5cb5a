#include "cyclops/truck/record_payloads.hpp"

#include <bit>
#include <cstring>

namespace cyclops::truck {

void PayloadWriter::U32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
}

void PayloadWriter::U64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
}

void PayloadWriter::F64(double v) {
  U64(std::bit_cast<std::uint64_t>(v));
}

void PayloadWriter::F32(float v) {
  U32(std::bit_cast<std::uint32_t>(v));
}

void PayloadWriter::Bytes(std::span<const std::uint8_t> v) {
  U32(static_cast<std::uint32_t>(v.size()));
  bytes_.insert(bytes_.end(), v.begin(), v.end());
}

void PayloadWriter::String(const std::string& s) {
  Bytes(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
}

bool PayloadReader::Have(std::size_t n) {
  if (!ok_ || bytes_.size() - at_ < n) {
    ok_ = false;
    return false;
  }
  return true;
}

std::uint8_t PayloadReader::U8() {
  return Have(1) ? bytes_[at_++] : std::uint8_t{0};
}

std::uint32_t PayloadReader::U32() {
  if (!Have(4)) {
    return 0;
  }
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    v |= static_cast<std::uint32_t>(bytes_[at_++]) << (8 * i);
  }
  return v;
}

std::uint64_t PayloadReader::U64() {
  if (!Have(8)) {
    return 0;
  }
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    v |= static_cast<std::uint64_t>(bytes_[at_++]) << (8 * i);
  }
  return v;
}

double PayloadReader::F64() {
  return std::bit_cast<double>(U64());
}

float PayloadReader::F32() {
  return std::bit_cast<float>(U32());
}

std::span<const std::uint8_t> PayloadReader::Bytes() {
  const std::uint32_t n = U32();
  if (!Have(n)) {
    return {};
  }
  const auto out = bytes_.subspan(at_, n);
  at_ += n;
  return out;
}

std::string PayloadReader::String() {
  const auto b = Bytes();
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

namespace {

// A value that may be unknown: a presence byte, then the value when present.
void PutOptional(PayloadWriter& w, const std::optional<double>& v) {
  w.Bool(v.has_value());
  if (v) {
    w.F64(*v);
  }
}

std::optional<double> GetOptional(PayloadReader& r) {
  if (!r.Bool()) {
    return std::nullopt;
  }
  return r.F64();
}

}  // namespace

void Put(PayloadWriter& w, const LaneEstimate& v) {
  w.F64(v.preview_m);
  w.F64(v.preview_error_m);
  w.F64(v.heading_error_rad);
  w.F64(v.curvature_per_m);
  w.F64(v.confidence);
  w.Time(v.stamp);
}

void Put(PayloadWriter& w, const TrailerEstimate& v) {
  w.F64(v.gap_m);
  w.F64(v.lateral_m);
  w.F64(v.confidence);
  w.Time(v.stamp);
}

void Put(PayloadWriter& w, const LidarReport& v) {
  w.Time(v.stamp);
  w.Bool(v.ahead.has_value());
  if (v.ahead) {
    Put(w, *v.ahead);
  }
}

void Put(PayloadWriter& w, const CameraReport& v) {
  w.Time(v.stamp);
  w.Bool(v.healthy);
}

void Put(PayloadWriter& w, const PlatoonState& v) {
  w.U32(v.truck_id);
  w.U32(v.sequence);
  w.Time(v.stamp);
  w.U8(static_cast<std::uint8_t>(v.mode));
  w.U32(v.faults);
  w.U32(v.cause);
  w.F64(v.speed_mps);
  w.F64(v.reference_mps);
  w.F64(v.gap_m);
  w.F64(v.gap_reference_m);
  PutOptional(w, v.lane_offset_m);
  PutOptional(w, v.lane_keeping_error_m);
  w.F64(v.target_speed_mps);
  w.F64(v.target_gap_m);
  w.F64(v.path_curvature_per_m);
  w.Bool(v.stop_platoon);
}

void Put(PayloadWriter& w, const CenterCommand& v) {
  w.U32(v.sequence);
  w.Time(v.stamp);
  w.F64(v.target_speed_mps);
  w.F64(v.target_gap_m);
  w.Bool(v.emergency_stop);
  w.Bool(v.clear_emergency_stop);
}

LaneEstimate GetLane(PayloadReader& r) {
  LaneEstimate v;
  v.preview_m = r.F64();
  v.preview_error_m = r.F64();
  v.heading_error_rad = r.F64();
  v.curvature_per_m = r.F64();
  v.confidence = r.F64();
  v.stamp = r.Time();
  return v;
}

TrailerEstimate GetTrailer(PayloadReader& r) {
  TrailerEstimate v;
  v.gap_m = r.F64();
  v.lateral_m = r.F64();
  v.confidence = r.F64();
  v.stamp = r.Time();
  return v;
}

LidarReport GetLidarReport(PayloadReader& r) {
  LidarReport v;
  v.stamp = r.Time();
  if (r.Bool()) {
    v.ahead = GetTrailer(r);
  }
  return v;
}

CameraReport GetCameraReport(PayloadReader& r) {
  CameraReport v;
  v.stamp = r.Time();
  v.healthy = r.Bool();
  return v;
}

PlatoonState GetPlatoonState(PayloadReader& r) {
  PlatoonState v;
  v.truck_id = r.U32();
  v.sequence = r.U32();
  v.stamp = r.Time();
  v.mode = static_cast<Mode>(r.U8());
  v.faults = r.U32();
  v.cause = r.U32();
  v.speed_mps = r.F64();
  v.reference_mps = r.F64();
  v.gap_m = r.F64();
  v.gap_reference_m = r.F64();
  v.lane_offset_m = GetOptional(r);
  v.lane_keeping_error_m = GetOptional(r);
  v.target_speed_mps = r.F64();
  v.target_gap_m = r.F64();
  v.path_curvature_per_m = r.F64();
  v.stop_platoon = r.Bool();
  return v;
}

CenterCommand GetCenter(PayloadReader& r) {
  CenterCommand v;
  v.sequence = r.U32();
  v.stamp = r.Time();
  v.target_speed_mps = r.F64();
  v.target_gap_m = r.F64();
  v.emergency_stop = r.Bool();
  v.clear_emergency_stop = r.Bool();
  return v;
}

}  // namespace cyclops::truck

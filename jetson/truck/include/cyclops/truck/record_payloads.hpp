#pragma once

// The payloads of a recording's records: fixed little-endian fields, floating point by its bit
// pattern, so that what a replay reproduces can be compared byte for byte.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/interfaces/messages.hpp"

namespace cyclops::truck {

class PayloadWriter {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(v); }
  void U32(std::uint32_t v);
  void U64(std::uint64_t v);
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v);
  void F32(float v);
  void Bool(bool v) { U8(v ? 1 : 0); }
  void Time(TimePoint t) { I64(t.time_since_epoch().count()); }
  // Length-prefixed.
  void Bytes(std::span<const std::uint8_t> v);
  void String(const std::string& s);

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t> Take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

// Reads fields in the order they were written; a short or malformed payload makes ok() false
// (and every later read yields zeros), so that a decoder checks once at the end.
class PayloadReader {
 public:
  explicit PayloadReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint8_t U8();
  std::uint32_t U32();
  std::uint64_t U64();
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64();
  float F32();
  bool Bool() { return U8() != 0; }
  TimePoint Time() { return TimePoint(Duration(I64())); }
  std::span<const std::uint8_t> Bytes();
  std::string String();

  // Every byte read, none missing.
  bool done() const { return ok_ && at_ == bytes_.size(); }
  bool ok() const { return ok_; }
  std::size_t remaining() const { return ok_ ? bytes_.size() - at_ : 0; }

 private:
  bool Have(std::size_t n);

  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

void Put(PayloadWriter& w, const LaneEstimate& v);
void Put(PayloadWriter& w, const TrailerEstimate& v);
void Put(PayloadWriter& w, const LidarReport& v);
void Put(PayloadWriter& w, const CameraReport& v);
void Put(PayloadWriter& w, const PlatoonState& v);
void Put(PayloadWriter& w, const CenterCommand& v);

LaneEstimate GetLane(PayloadReader& r);
TrailerEstimate GetTrailer(PayloadReader& r);
LidarReport GetLidarReport(PayloadReader& r);
CameraReport GetCameraReport(PayloadReader& r);
PlatoonState GetPlatoonState(PayloadReader& r);
CenterCommand GetCenter(PayloadReader& r);

}  // namespace cyclops::truck

#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

namespace cyclops::comms::viewer {

// A log time as the viewers' {sec, nsec}; a time before the epoch is written as 0.
inline nlohmann::json JsonTime(std::int64_t stamp_ns) {
  const std::int64_t ns = stamp_ns < 0 ? 0 : stamp_ns;
  return {{"sec", ns / 1'000'000'000}, {"nsec", ns % 1'000'000'000}};
}

}  // namespace cyclops::comms::viewer

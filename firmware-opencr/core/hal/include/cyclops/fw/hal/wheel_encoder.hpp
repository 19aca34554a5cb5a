#pragma once

#include <cstdint>

namespace cyclops::fw::hal {

struct EncoderReading {
  // Quadrature edges counted since boot, signed by direction.
  std::int32_t count = 0;
  // Clock time of the newest counted edge (0 before the first).
  std::uint64_t last_edge_us = 0;
};

// The wheel encoder: edges are counted and timestamped in the edge interrupt.
class WheelEncoder {
 public:
  virtual EncoderReading Read() const = 0;

 protected:
  ~WheelEncoder() = default;
};

}  // namespace cyclops::fw::hal

#pragma once

#include "cyclops/fw/hal/byte_channel.hpp"
#include "cyclops/fw/hal/clock.hpp"
#include "cyclops/fw/hal/param_store.hpp"
#include "cyclops/fw/hal/pulse_output.hpp"
#include "cyclops/fw/hal/watchdog.hpp"
#include "cyclops/fw/hal/wheel_encoder.hpp"
#include "link.pb.h"

namespace cyclops::fw::hal {

// Everything the core needs from a board; an app/ composition root fills it in.
struct Board {
  const Clock& clock;
  ByteChannel& link;
  PulseOutput& esc;
  PulseOutput& servo;
  WheelEncoder& encoder;
  Watchdog& watchdog;
  ParamStore& param_store;
  cyclops_link_ResetCause reset_cause;
};

}  // namespace cyclops::fw::hal

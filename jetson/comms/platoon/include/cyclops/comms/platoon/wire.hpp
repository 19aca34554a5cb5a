#pragma once

// The truck stack's messages on the platoon network's wire types (proto/platoon.idl), both
// ways. Incoming samples are checked: a mode out of range or a number that is not finite (a
// foreign or broken sender) is refused with the reason, never handed to the stack.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cyclops/common/clock.hpp"
#include "cyclops/common/status.hpp"
#include "cyclops/interfaces/messages.hpp"
#include "platoon.h"

namespace cyclops::comms::platoon {

using WireState = cyclops_msg_dds__TruckState_;
using WireCommand = cyclops_msg_dds__PlatoonCommand_;
using WireEvent = cyclops_msg_dds__PlatoonEvent_;
using WirePose = cyclops_msg_dds__TruckPose_;

// A camera preview as it is held once taken (the wire's sequence is the middleware's buffer).
struct CameraPreview {
  std::uint32_t truck_id = 0;
  std::int64_t stamp_ns = 0;
  std::vector<std::uint8_t> jpeg;
};
// The most a preview carries (platoon.idl's bound).
inline constexpr std::size_t kMaxPreviewBytes = 262144;

// `stamp_ns`: the sender's wall clock.
WireState ToWire(const PlatoonState& state, std::int64_t stamp_ns);
// `local_stamp`: when it was sent, on the receiver's own clock.
Result<PlatoonState> FromWire(const WireState& wire, TimePoint local_stamp);

// The issuer is cut to the wire's 31 characters.
WireCommand ToWire(const CenterCommand& command, std::string_view issuer, std::int64_t stamp_ns);
// The stack orders commands by `sequence`, so the receiver numbers them itself: commands from
// a restarted centre or from two issuers would otherwise compare wrongly.
Result<CenterCommand> FromWire(const WireCommand& wire, std::uint32_t local_sequence,
                               TimePoint local_stamp);

// A mode change of one truck, with its text: "FV1 NORMAL -> DEGRADED (camera_unhealthy)";
// with `from` the mode itself, the truck's first state: "FV1 in SAFE_STOP (firmware_link)".
WireEvent ModeChangeEvent(std::uint32_t truck_id, std::uint32_t sequence, std::int64_t stamp_ns,
                          Mode from, const PlatoonState& now);
Result<Mode> ModeFromWire(std::uint8_t mode);

// The name the platoon uses for a truck: LV for 0, FV<i> for the i-th follower.
std::string TruckName(std::uint32_t truck_id);

// What a fixed-size wire string holds, up to its terminator or its end.
std::string WireString(const char* chars, std::size_t capacity);

}  // namespace cyclops::comms::platoon

#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace cyclops::comms::viewer {

// RFC 4648 base64 with padding: how JSON carries a message's bytes (Foxglove's `data` fields).
std::string Base64(std::span<const std::uint8_t> bytes);

}  // namespace cyclops::comms::viewer

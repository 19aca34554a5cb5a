#include "cyclops/link/endpoint.hpp"

namespace cyclops::link {

void Endpoint::RestartSession() {
  rx_sequence_.Reset();
  decoder_.Reset();
}

bool Endpoint::DecodeFrame() {
  const framing::Frame& frame = decoder_.frame();
  // A Hello opens a session, and the sender may have restarted its numbering with it.
  if (frame.header.type == static_cast<std::uint8_t>(MessageType::kHello)) {
    rx_sequence_.Reset();
  }
  rx_sequence_.Observe(frame.header.sequence);
  if (!IsKnownMessageType(frame.header.type)) {
    ++unknown_types_;
    return false;
  }
  message_.type = static_cast<MessageType>(frame.header.type);
  message_.sequence = frame.header.sequence;
  bool ok = false;
  switch (message_.type) {
    case MessageType::kDriveCommand:
      ok = DecodePayload(frame.payload, message_.drive_command);
      break;
    case MessageType::kTelemetry:
      ok = DecodePayload(frame.payload, message_.telemetry);
      break;
    case MessageType::kHeartbeat:
      ok = DecodePayload(frame.payload, message_.heartbeat);
      break;
    case MessageType::kHello:
      ok = DecodePayload(frame.payload, message_.hello);
      break;
    case MessageType::kParamSet:
      ok = DecodePayload(frame.payload, message_.param_set);
      break;
    case MessageType::kParamGet:
      ok = DecodePayload(frame.payload, message_.param_get);
      break;
    case MessageType::kParamValue:
      ok = DecodePayload(frame.payload, message_.param_value);
      break;
    case MessageType::kLog:
      ok = DecodePayload(frame.payload, message_.log);
      break;
    case MessageType::kParamSave:
      ok = DecodePayload(frame.payload, message_.param_save);
      break;
  }
  if (!ok) {
    ++decode_errors_;
  }
  return ok;
}

cyclops_link_LinkCounters Endpoint::counters() const {
  const framing::FrameCounters& f = decoder_.counters();
  cyclops_link_LinkCounters c = cyclops_link_LinkCounters_init_zero;
  c.frames_ok = f.frames_ok;
  c.crc_errors = f.crc_errors;
  c.cobs_errors = f.cobs_errors;
  c.oversize_frames = f.oversize_frames;
  c.runt_frames = f.runt_frames;
  c.unknown_versions = f.unknown_versions;
  c.reserved_flags = f.reserved_flags;
  c.unknown_types = unknown_types_;
  c.decode_errors = decode_errors_;
  c.sequence_lost = rx_sequence_.lost();
  c.sequence_duplicates = rx_sequence_.duplicates();
  c.sequence_stale = rx_sequence_.stale();
  c.commands_rejected = commands_rejected_;
  c.tx_overflows = tx_overflows_;
  return c;
}

}  // namespace cyclops::link

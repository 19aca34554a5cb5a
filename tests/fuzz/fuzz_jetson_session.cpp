// (d) The Jetson's link fed arbitrary firmware bytes over time (records: see fuzz_support.hpp).
// The harness never sets a setpoint, never arms and never e-stops. Property: whatever the
// "firmware" says, the link never sends a DriveCommand; it reports CONNECTED only after a
// compatible firmware Hello; the telemetry it exposes arrived while connected.

#include <cstdlib>

#include "cyclops/common/memory_stream.hpp"
#include "cyclops/comms/opencr_link.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace link = cyclops::link;
  cyclops::ManualClock clock;
  cyclops::MemoryStream stream;
  cyclops::comms::OpencrLink opencr(stream, clock);
  for (const cyclops::fuzz::Record& record : cyclops::fuzz::ParseRecords(data, size)) {
    stream.Feed(record.bytes);
    opencr.Poll();
    clock.Advance(std::chrono::milliseconds(record.advance_ms));
    opencr.Poll();
    if (opencr.state() == cyclops::comms::LinkState::kConnected &&
        (!opencr.firmware() || opencr.firmware()->schema_hash != link::kSchemaHash ||
         opencr.firmware()->protocol_version != link::kProtocolVersion)) {
      cyclops::fuzz::Fail("connected to an incompatible firmware");
    }
    opencr.TakeLogs();
    // Replies are kept by request id: take those of an id the input picks, as a requester would.
    opencr.TakeParamValues(record.advance_ms);
  }
  for (const auto& frame : cyclops::fuzz::WholeBufferFrames(stream.written)) {
    if (frame.header.type == static_cast<std::uint8_t>(link::MessageType::kDriveCommand)) {
      cyclops::fuzz::Fail("the link sent a DriveCommand it was never asked for");
    }
  }
  return 0;
}

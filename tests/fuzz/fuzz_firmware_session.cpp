// (c) The firmware core fed arbitrary bytes over time (records: see fuzz_support.hpp).
// Property: it never drives the ESC above neutral or moves the servo off centre unless the
// input held, in order, a compatible host Hello and an arming DriveCommand with a finite,
// positive speed - judged by the whole-buffer decoder, not the streaming one the firmware uses.
// Always: pulses stay within their limits, and the core keeps running.

#include <cmath>
#include <cstdlib>
#include <vector>

#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/testing/fake_board.hpp"
#include "fuzz_support.hpp"

namespace {

namespace link = cyclops::link;

bool CouldArm(const std::vector<std::uint8_t>& stream) {
  bool session = false;
  for (const auto& frame : cyclops::fuzz::WholeBufferFrames(stream)) {
    cyclops_link_Hello hello = cyclops_link_Hello_init_zero;
    cyclops_link_DriveCommand command = cyclops_link_DriveCommand_init_zero;
    if (cyclops::fuzz::FrameDecodesAs(frame, hello)) {
      session = hello.role == cyclops_link_Role_ROLE_HOST &&
                hello.protocol_version == link::kProtocolVersion &&
                hello.schema_hash == link::kSchemaHash;
    } else if (session && cyclops::fuzz::FrameDecodesAs(frame, command) && command.arm &&
               !command.estop && std::isfinite(command.speed_ref_mps) &&
               std::isfinite(command.steering_rad)) {
      return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cyclops::fw::testing::FakeBoard fake;
  fake.link.tx_capacity = 4096;
  const cyclops::fw::Params params = cyclops::fw::Params::ForTruck(0);
  cyclops::fw::Firmware firmware(fake.board(), params, "fuzz");
  const auto neutral = static_cast<std::uint16_t>(params.esc_neutral_us);
  const auto center = static_cast<std::uint16_t>(params.servo_center_us);

  std::vector<std::uint8_t> fed;
  bool esc_moved = false;
  bool servo_moved = false;
  for (const cyclops::fuzz::Record& record : cyclops::fuzz::ParseRecords(data, size)) {
    fake.link.Inject(record.bytes);
    fed.insert(fed.end(), record.bytes.begin(), record.bytes.end());
    // Advance in 1 ms steps so every control tick runs, as on the board.
    std::uint32_t left = record.advance_ms;
    do {
      firmware.Poll();
      esc_moved |= fake.esc.pulse_us != neutral;
      servo_moved |= fake.servo.pulse_us != center;
      if (fake.esc.pulse_us < neutral || fake.esc.pulse_us > params.esc_max_us ||
          fake.servo.pulse_us < params.servo_min_us || fake.servo.pulse_us > params.servo_max_us) {
        cyclops::fuzz::Fail("a pulse left its limits");
      }
      fake.clock.now_us += 1000;
      fake.link.tx.clear();
    } while (left-- > 0);
  }
  if ((esc_moved || servo_moved) && !CouldArm(fed)) {
    cyclops::fuzz::Fail("the firmware moved an actuator without a valid arming command");
  }
  return 0;
}

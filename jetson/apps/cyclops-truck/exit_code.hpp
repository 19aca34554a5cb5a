#pragma once

// cyclops-truck's exit codes, as docs/hardware.md ("Exit codes") and --help list them.

namespace cyclops::apps {

enum class ExitCode : int {
  // Stopped, and the firmware acknowledged; with --replay, every output reproduced.
  kOk = 0,
  kUnexpectedError = 1,  // the message follows "cyclops-truck:"
  // The message names the file, the key and the reason; with --replay, a recording that does
  // not fit.
  kBadConfiguration = 2,
  kCannotOpen = 3,  // the port, the camera, the lidar, the recording file or the platoon network
  // The firmware was not connected, or --shutdown-timeout passed.
  kStopNotAcknowledged = 4,
  kReplayDiverged = 5,
};

constexpr int ToInt(ExitCode code) {
  return static_cast<int>(code);
}

// The same, for --help.
inline constexpr const char* kExitCodesHelp =
    "Exit codes:\n"
    "  0  stopped, and the firmware acknowledged (--replay: every output reproduced)\n"
    "  1  unexpected error\n"
    "  2  bad configuration: the file, the key and the reason (--replay: a recording that does\n"
    "     not fit)\n"
    "  3  the port, the camera, the lidar, the recording file or the platoon network cannot be\n"
    "     opened\n"
    "  4  the stop was not acknowledged: the firmware was not connected, or --shutdown-timeout\n"
    "     passed\n"
    "  5  --replay diverged";

}  // namespace cyclops::apps

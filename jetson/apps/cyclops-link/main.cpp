// cyclops-link: a console for the Jetson <-> OpenCR link. Connects to the firmware over a serial
// port, shows its Hello and live telemetry, drives it, e-stops it, and gets and sets parameters.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"

namespace {

int Run(int argc, char** argv) {
  using cyclops::tools::ConnectOptions;
  CLI::App app{"Console for the Jetson <-> OpenCR firmware link.", "cyclops-link"};
  app.require_subcommand(1);
  ConnectOptions options;
  double connect_timeout_s = 3.0;
  int truck_id = -1;
  app.add_option("--port", options.port, "Serial port of the OpenCR (e.g. /dev/ttyACM0)")
      ->required();
  app.add_option("--baud", options.baud_rate, "Baud rate")->capture_default_str();
  app.add_option("--connect-timeout", connect_timeout_s, "Seconds to wait for the firmware")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--truck", truck_id, "Refuse a firmware that reports another truck id")
      ->check(CLI::Range(0, 15));

  auto* info = app.add_subcommand("info", "Show the firmware's Hello, state and link counters");

  double duration_s = 0.0;
  double rate_hz = 5.0;
  auto* monitor = app.add_subcommand("monitor", "Print live telemetry");
  monitor->add_option("--duration", duration_s, "Seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  monitor->add_option("--rate", rate_hz, "Lines per second")->check(CLI::Range(0.1, 50.0));

  float speed_mps = 0.0f;
  float steering_rad = 0.0f;
  double drive_s = 2.0;
  auto* drive = app.add_subcommand("drive", "Arm, drive at a speed, then stop");
  drive->add_option("--speed", speed_mps, "Speed reference, m/s")
      ->required()
      ->check(CLI::Range(0.0f, 3.0f));
  drive->add_option("--steer", steering_rad, "Steering angle, rad (positive left)")
      ->check(CLI::Range(-0.6f, 0.6f));
  drive->add_option("--duration", drive_s, "Seconds")->check(CLI::PositiveNumber);
  drive->add_option("--rate", rate_hz, "Telemetry lines per second")->check(CLI::Range(0.1, 50.0));
  double silent_after_s = 0.0;
  drive
      ->add_option("--go-silent-after", silent_after_s,
                   "Stop sending commands after this many seconds and keep listening, to watch "
                   "the firmware's command watchdog")
      ->check(CLI::NonNegativeNumber);

  auto* estop = app.add_subcommand("estop", "Latch the firmware's e-stop");
  auto* clear =
      app.add_subcommand("clear-estop", "Clear a latched e-stop (the truck stays disarmed)");

  auto* param = app.add_subcommand("param", "Firmware parameters");
  param->require_subcommand(1);
  auto* list = param->add_subcommand("list", "Every parameter with its value and range");
  std::string name;
  float value = 0.0f;
  auto* get = param->add_subcommand("get", "One parameter");
  get->add_option("name", name, "Parameter name, e.g. speed_kp")->required();
  auto* set = param->add_subcommand("set", "Set a parameter (acknowledged by the firmware)");
  set->add_option("name", name, "Parameter name")->required();
  set->add_option("value", value, "New value, in the unit of its name")->required();
  bool restore_defaults = false;
  auto* save = param->add_subcommand(
      "save", "Write the parameters in force to the firmware's flash (only while disarmed)");
  save->add_flag("--defaults", restore_defaults, "Restore the build's defaults first");

  CLI11_PARSE(app, argc, argv);
  options.connect_timeout =
      std::chrono::milliseconds(static_cast<long long>(connect_timeout_s * 1000.0));
  if (truck_id >= 0) {
    options.truck_id = static_cast<std::uint32_t>(truck_id);
  }

  namespace tools = cyclops::tools;
  tools::InstallStopHandler();
  int exit_code = 0;
  auto session = tools::Session::Connect(options, exit_code);
  if (!session) {
    return exit_code;
  }
  if (info->parsed()) {
    return tools::ShowInfo(*session);
  }
  if (monitor->parsed()) {
    return tools::Monitor(*session, duration_s, rate_hz);
  }
  if (drive->parsed()) {
    return tools::Drive(*session, speed_mps, steering_rad, drive_s, rate_hz, silent_after_s);
  }
  if (estop->parsed() || clear->parsed()) {
    return tools::EmergencyStop(*session, clear->parsed());
  }
  if (list->parsed()) {
    return tools::ListParams(*session);
  }
  if (get->parsed()) {
    return tools::GetParam(*session, name);
  }
  if (set->parsed()) {
    return tools::SetParam(*session, name, value);
  }
  if (save->parsed()) {
    return tools::SaveParams(*session, restore_defaults);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclops-link: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "cyclops-link: unexpected error\n");
  }
  return 1;
}

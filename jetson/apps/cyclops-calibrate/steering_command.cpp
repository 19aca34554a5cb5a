#include "steering_command.hpp"

#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "steering_trim.hpp"

namespace cyclops::tools {
namespace {

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

std::optional<float> ReadParam(Session& session, cyclops_link_ParamId id) {
  for (const cyclops_link_ParamValue& v :
       session.AwaitReplies(session.link().RequestParam(id), 1, 1.0)) {
    if (v.status == cyclops_link_ParamStatus_PARAM_STATUS_OK) {
      return v.value;
    }
  }
  return std::nullopt;
}

}  // namespace

void AddSteeringCommand(CLI::App& app, SteeringOptions& o) {
  auto* steering = app.add_subcommand(
      "steering",
      "Estimate the steering servo's trim from a run's per-truck CSV (straight, steady lane "
      "keeping) and the SERVO_CENTER_US that removes it");
  steering->add_option("--csv", o.csv, "The run's per-truck CSV (cyclops-sim <run>/<truck>.csv)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* port = steering->add_option(
      "--port", o.port, "The truck's OpenCR: read its servo centre and scale (and --apply)");
  steering->add_option("--baud", o.baud_rate, "Baud rate")->capture_default_str();
  steering->add_option("--connect-timeout", o.connect_timeout_s, "Seconds to wait for the firmware")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  steering
      ->add_option("--servo-center-us", o.servo_center_us,
                   "Without --port: the SERVO_CENTER_US the run was driven with")
      ->capture_default_str()
      ->check(CLI::Range(800.0, 2200.0));
  steering
      ->add_option("--servo-scale-us-per-rad", o.servo_scale_us_per_rad,
                   "Without --port: the run's SERVO_SCALE_US_PER_RAD")
      ->capture_default_str()
      ->check(CLI::Range(-5000.0, 5000.0));
  steering->add_option("--min-speed-mps", o.min_speed_mps, "Slower samples are not used")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  steering
      ->add_option("--max-lateral-error-m", o.max_lateral_error_m,
                   "Samples farther from the lane centre are not used")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  steering->add_option("--after-curve-s", o.after_curve_s, "Settling time after a curve")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  steering->add_option("--before-curve-s", o.before_curve_s, "Margin before the next curve")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  steering->add_option("--min-duration-s", o.min_duration_s, "Usable driving needed, seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  auto* apply =
      steering->add_flag("--apply", o.apply, "Send the new SERVO_CENTER_US (needs --port)")
          ->needs(port);
  steering->add_flag("--save", o.save, "Then write the firmware's parameters to its flash")
      ->needs(apply);
}

int SteeringCommand(const SteeringOptions& o) {
  Result<std::vector<calibration::SteeringSample>> samples = calibration::ReadRunCsv(o.csv);
  if (!samples.ok()) {
    std::fprintf(stderr, "cyclops-calibrate: %s\n", samples.status().message().c_str());
    return samples.status().code() == StatusCode::kNotFound ? kExitUsage : kExitFailed;
  }
  calibration::SteeringTrimConfig config;
  config.min_speed_mps = o.min_speed_mps;
  config.max_lateral_error_m = o.max_lateral_error_m;
  config.after_curve_s = o.after_curve_s;
  config.before_curve_s = o.before_curve_s;
  config.min_duration_s = o.min_duration_s;
  const Result<calibration::SteeringTrim> trim =
      calibration::EstimateSteeringTrim(*samples, config);
  if (!trim.ok()) {
    std::fprintf(stderr, "cyclops-calibrate: %s: %s\n", o.csv.c_str(),
                 trim.status().message().c_str());
    return kExitFailed;
  }
  std::printf(
      "%s: %zu samples, %.1f s of steady lane keeping on straights\n"
      "mean steering command %+.5f rad (sd %.5f, standard error %.5f), mean lateral error "
      "%+.4f m\n"
      "servo trim %+.5f rad (%+.3f deg): the wheels' angle at a zero command, positive left\n",
      o.csv.c_str(), trim->samples, trim->duration_s, trim->mean_steer_cmd_rad, trim->sd_rad,
      trim->standard_error_rad, trim->mean_lateral_error_m, trim->trim_rad,
      trim->trim_rad * 180.0 / 3.14159265358979323846);

  std::unique_ptr<Session> session;
  double center_us = o.servo_center_us;
  double scale_us_per_rad = o.servo_scale_us_per_rad;
  if (!o.port.empty()) {
    ConnectOptions connect;
    connect.port = o.port;
    connect.baud_rate = o.baud_rate;
    connect.connect_timeout =
        std::chrono::milliseconds(static_cast<long long>(o.connect_timeout_s * 1000.0));
    int code = 0;
    session = Session::Connect(connect, code);
    if (!session) {
      return kExitFailed;
    }
    const std::optional<float> center =
        ReadParam(*session, cyclops_link_ParamId_PARAM_SERVO_CENTER_US);
    const std::optional<float> scale =
        ReadParam(*session, cyclops_link_ParamId_PARAM_SERVO_SCALE_US_PER_RAD);
    if (!center || !scale) {
      std::fprintf(stderr,
                   "cyclops-calibrate: %s: the firmware did not answer for its servo "
                   "centre and scale\n",
                   o.port.c_str());
      return kExitFailed;
    }
    center_us = static_cast<double>(*center);
    scale_us_per_rad = static_cast<double>(*scale);
  }
  const calibration::ServoCentreCorrection correction =
      calibration::CorrectServoCentre(*trim, center_us, scale_us_per_rad);
  std::printf("servo_center_us %.0f -> %.0f (%+.0f us; %.2f before rounding), at %.4g us/rad\n",
              center_us, correction.center_us, correction.change_us, correction.exact_us,
              scale_us_per_rad);
  if (!o.apply) {
    std::printf("to send it: cyclops-link --port PORT param set servo_center_us %.0f\n",
                correction.center_us);
    return 0;
  }
  if (SetParam(*session, "servo_center_us", static_cast<float>(correction.center_us)) != 0) {
    return kExitFailed;
  }
  if (o.save && SaveParams(*session, false) != 0) {
    return kExitFailed;
  }
  return 0;
}

}  // namespace cyclops::tools

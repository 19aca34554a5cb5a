// The firmware's speed loop closed on the bench plant (the truck's Table II motor map, a
// 0.25 s lag driven and 0.8 s coasting, the 60-count encoder): the whole firmware core, commanded
// over the link by a test host at 50 Hz, stepped in 1 ms of fake time. Reports step-response
// figures, and compares anti-windup and loop periods as the paper's design choices.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cyclops/fw/firmware.hpp"
#include "cyclops/fw/testing/fake_board.hpp"
#include "cyclops/link/endpoint.hpp"
#include "plant.hpp"

namespace cyclops::fw {
namespace {

struct StepResponse {
  float overshoot_pct = 0.0f;
  float rise_s = 0.0f;      // 10 % to 90 %
  float settling_s = 0.0f;  // last entry into the 2 % band
  float final_error_mps = 0.0f;
  float rms_error_mps = 0.0f;     // over the whole run
  float overshoot_area_m = 0.0f;  // the integral of the speed above the target
};

// The firmware on the bench plant, driven along `reference(t)`.
class ClosedLoop {
 public:
  explicit ClosedLoop(const Params& params)
      : plant_(sim::Plant::Defaults(params.motor_a_mps_per_us2, params.motor_b_mps_per_us,
                                    params.motor_c_mps)),
        firmware_(hal::Board{fake_.clock, fake_.link, plant_.esc(), plant_.servo(), plant_,
                             fake_.watchdog, fake_.param_store,
                             cyclops_link_ResetCause_RESET_CAUSE_POWER_ON},
                  params, "closed-loop") {
    const cyclops_link_Hello hello = link::HostHello(1);
    fake_.link.Inject(host_.Encode(hello));
  }

  template <class Reference>
  std::vector<float> Run(double seconds, Reference&& reference) {
    std::vector<float> speed;
    const auto steps = static_cast<int>(seconds * 1000.0);
    for (int ms = 0; ms < steps; ++ms) {
      if (ms % 20 == 0) {
        cyclops_link_DriveCommand c = cyclops_link_DriveCommand_init_zero;
        c.sequence = ++sequence_;
        c.speed_ref_mps = reference(ms * 1e-3);
        c.arm = sequence_ == 1;
        fake_.link.Inject(host_.Encode(c));
      }
      fake_.clock.now_us += 1000;
      plant_.Advance(fake_.clock.now_us);
      firmware_.Poll();
      fake_.link.tx.clear();
      speed.push_back(plant_.speed_mps());
    }
    return speed;
  }

 private:
  testing::FakeBoard fake_;
  sim::Plant plant_;
  Firmware firmware_;
  link::Endpoint host_;
  std::uint32_t sequence_ = 0;
};

StepResponse Step(const Params& params, float target_mps, double seconds = 6.0) {
  ClosedLoop loop(params);
  const std::vector<float> v = loop.Run(seconds, [&](double) { return target_mps; });
  StepResponse r;
  const float peak = *std::max_element(v.begin(), v.end());
  r.overshoot_pct = std::max(0.0f, (peak - target_mps) / target_mps * 100.0f);
  const auto first_at = [&](float level) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] >= level) {
        return static_cast<float>(i) * 1e-3f;
      }
    }
    return static_cast<float>(v.size()) * 1e-3f;
  };
  r.rise_s = first_at(0.9f * target_mps) - first_at(0.1f * target_mps);
  std::size_t last_outside = 0;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::fabs(v[i] - target_mps) > 0.02f * target_mps) {
      last_outside = i + 1;
    }
    sum_sq += static_cast<double>((v[i] - target_mps) * (v[i] - target_mps));
    r.overshoot_area_m += std::max(0.0f, v[i] - target_mps) * 1e-3f;
  }
  r.settling_s = static_cast<float>(last_outside) * 1e-3f;
  r.final_error_mps = v.back() - target_mps;
  r.rms_error_mps = static_cast<float>(std::sqrt(sum_sq / static_cast<double>(v.size())));
  return r;
}

void Print(const char* what, const StepResponse& r) {
  std::printf(
      "%-44s overshoot %5.2f %% (%.4f m above)  rise %4.2f s  settling(2%%) %4.2f s  final %+.4f "
      "m/s\n",
      what, static_cast<double>(r.overshoot_pct), static_cast<double>(r.overshoot_area_m),
      static_cast<double>(r.rise_s), static_cast<double>(r.settling_s),
      static_cast<double>(r.final_error_mps));
}

TEST(ClosedLoop, PaperGainsReachAStepToOneMetrePerSecond) {
  for (std::uint32_t truck = 0; truck < 3; ++truck) {
    const StepResponse r = Step(Params::ForTruck(truck), 1.0f);
    char label[64];
    std::snprintf(label, sizeof label, "truck %u, step 0 -> 1.0 m/s, T_s 10 ms:", truck);
    Print(label, r);
    EXPECT_LT(std::fabs(r.final_error_mps), 0.02f) << "truck " << truck;
    EXPECT_LT(r.settling_s, 4.0f) << "truck " << truck;
    EXPECT_LT(r.overshoot_pct, 20.0f) << "truck " << truck;
  }
}

// The paper's K_A = 0.0001 enters eq. (1) unscaled by T_s, so at 10 ms it removes a ten-
// thousandth of the saturation excess per tick: it shortens the windup but cannot move the
// first peak. (The original code's A += K_a (u_bar - u) / dt with K_a 0.01 at 0.1 s is 1000 times
// stronger.) A larger K_A shows what back-calculation can do.
TEST(ClosedLoop, AntiWindupCutsTheOvershootAfterSaturation) {
  // A step to 1.9 m/s saturates the command at V^max = 2 m/s while the truck accelerates.
  Params no_aw = Params::ForTruck(0);
  no_aw.speed_ka = 0.0f;
  Params paper = no_aw;
  paper.speed_ka = 0.0001f;
  Params strong = no_aw;
  strong.speed_ka = 0.05f;
  const StepResponse a = Step(no_aw, 1.9f);
  const StepResponse b = Step(paper, 1.9f);
  const StepResponse c = Step(strong, 1.9f);
  Print("step 0 -> 1.9 m/s, K_A = 0:", a);
  Print("step 0 -> 1.9 m/s, K_A = 0.0001 (paper):", b);
  Print("step 0 -> 1.9 m/s, K_A = 0.05:", c);
  EXPECT_GT(a.overshoot_pct, 0.0f);
  EXPECT_LE(b.overshoot_pct, a.overshoot_pct);
  EXPECT_LT(b.overshoot_area_m, a.overshoot_area_m);
  EXPECT_LT(b.settling_s, a.settling_s);
  EXPECT_LT(c.overshoot_pct, 0.5f * a.overshoot_pct);
  EXPECT_LT(c.settling_s, 0.5f * a.settling_s);
}

TEST(ClosedLoop, TenMillisecondsTracksBetterThanTheOriginalHundred) {
  // The original ran the loop at 100 ms; the firmware's default is 10 ms. Same gains.
  Params fast = Params::ForTruck(0);
  Params slow = fast;
  slow.loop_period_ms = 100.0f;
  const StepResponse f = Step(fast, 1.0f);
  const StepResponse s = Step(slow, 1.0f);
  Print("step 0 -> 1.0 m/s, T_s 10 ms:", f);
  Print("step 0 -> 1.0 m/s, T_s 100 ms:", s);
  EXPECT_LT(f.overshoot_pct, s.overshoot_pct);
  EXPECT_LT(f.rms_error_mps, s.rms_error_mps);

  // And along the paper's Scenario 1 speed profile: 0.6 m/s, ramping to 1.2 m/s.
  auto profile = [](double t) {
    return static_cast<float>(t < 3.0 ? 0.6 : std::min(1.2, 0.6 + 0.2 * (t - 3.0)));
  };
  auto tracking_rms = [&](const Params& p) {
    ClosedLoop loop(p);
    const std::vector<float> v = loop.Run(12.0, profile);
    double sum_sq = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 2000; i < v.size(); ++i) {  // after the start-up
      const double e = static_cast<double>(v[i] - profile(static_cast<double>(i) * 1e-3));
      sum_sq += e * e;
      ++n;
    }
    return std::sqrt(sum_sq / static_cast<double>(n));
  };
  const double fast_rms = tracking_rms(fast);
  const double slow_rms = tracking_rms(slow);
  std::printf("Scenario 1 profile, RMS speed error: T_s 10 ms %.4f m/s, T_s 100 ms %.4f m/s\n",
              fast_rms, slow_rms);
  EXPECT_LT(fast_rms, slow_rms);
}

}  // namespace
}  // namespace cyclops::fw

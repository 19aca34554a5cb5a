#pragma once

namespace cyclops::fw {

struct SpeedLoopTerms {
  float ff_mps = 0.0f;
  float p_mps = 0.0f;
  float i_mps = 0.0f;
  float aw_mps = 0.0f;
  float unsaturated_mps = 0.0f;
  // sat(u, 0, V^max): the speed command handed to the inverse motor map.
  float command_mps = 0.0f;
};

// The paper's FF + anti-windup PI speed loop, eq. (1)-(3):
//   u(k) = K_F v_r(k) + K_P e(k) + sum_{j<=k} K_I e(j) T_s + sum_{j<k} K_A (u_bar(j) - u(j))
//   u_bar = sat(u, 0, V^max),  e = v_r - v.
class SpeedController {
 public:
  struct Gains {
    float kf;
    float kp;
    float ki_per_s;
    float ka;
    float max_mps;
  };

  explicit SpeedController(const Gains& gains) : gains_(gains) {}

  // New gains take effect at the next step; the integrator carries over.
  void set_gains(const Gains& gains) { gains_ = gains; }

  const SpeedLoopTerms& Step(float reference_mps, float measured_mps, float dt_s);
  // Clears the integrator and the anti-windup sum: on stop, disarm and e-stop.
  void Reset();

  const SpeedLoopTerms& terms() const { return terms_; }

 private:
  Gains gains_;
  float integral_mps_ = 0.0f;
  float anti_windup_mps_ = 0.0f;
  SpeedLoopTerms terms_{};
};

}  // namespace cyclops::fw

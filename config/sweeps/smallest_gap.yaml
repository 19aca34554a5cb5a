# The gap and speed grid behind "the smallest stable gap against speed" (docs/experiments.md), on
# paper Scenario 2's platoon: each point a constant target speed and gap from t 0. V_r^max is
# raised from the paper's 1.4 m/s to 1.7 so that 1.5 m/s is driven and the followers have room
# above it to close their gaps.
scenario: ../scenarios/paper_scenario2.yaml
grid:
  target_speed_mps: [0.6, 0.8, 1.0, 1.2, 1.4, 1.5]
  target_gap_m: [0.4, 0.5, 0.6]
  duration_s: [40]
  max_speed_mps: [1.7]

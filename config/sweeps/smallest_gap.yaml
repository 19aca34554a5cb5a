# The gap and speed grid behind "the smallest stable gap against speed" (docs/experiments.md), on
# paper Scenario 2's platoon: each point a constant target speed and gap from t 0.
scenario: ../scenarios/paper_scenario2.yaml
grid:
  target_speed_mps: [0.6, 0.8, 1.0, 1.2, 1.4, 1.5]
  target_gap_m: [0.4, 0.5, 0.6]
  duration_s: [40]

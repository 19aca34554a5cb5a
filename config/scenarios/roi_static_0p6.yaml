# The paper's dynamic-ROI experiment (section V-A): three trucks at 1.0 m/s and a 0.6 m gap,
# where the preceding trailer covers much of each follower's bird's-eye view. This run: the
# lane detector's ROI is 'static' (wedge: the trailer's shadow from the lidar track is masked;
# static: nothing is masked).
name: roi-static-0p6
description: 1.0 m/s at a 0.6 m gap, lane detector ROI static
seed: 1
duration_s: 40
track: ../tracks/k_track_oval.yaml
lane: outer
start_s_m: 7.0
initial_gap_m: 0.6
trucks:
  - {name: LV, id: 0}
  - {name: FV1, id: 1}
  - {name: FV2, id: 2}
center:
  schedule:
    - {t_s: 0, speed_mps: 1.0, gap_m: 0.6}
network: {delay_ms: 5, jitter_ms: 5, loss: 0.01}
perception: {mode: sensors, roi: static}

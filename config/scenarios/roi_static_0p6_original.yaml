# The paper's dynamic-ROI experiment (section V-A) with the ORIGINAL implementation's lane
# detector (perception/lane/baseline_lane_detector.hpp, re-implemented from its description):
# three trucks at 1.0 m/s and a 0.6 m gap, its static ROI. Observed here (docs/experiments.md): at
# the first curve's entry the original's windows slide off the dashed divider, and the leader
# itself ends up driving on the outer line; so the paper's static-against-dynamic comparison is
# not reproduced with it.
name: roi-static-0p6-original
description: the original lane detector at 1.0 m/s and a 0.6 m gap, its static ROI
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
perception: {mode: sensors, roi: static, detector: original}

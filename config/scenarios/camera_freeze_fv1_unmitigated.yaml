# The paper's camera failure (section V-B) without the mitigation, as on the original trucks:
# FV1's camera freezes at the end of a straight at 0.8 m/s and a 0.8 m gap, nothing checks the
# frames, the lane detector keeps finding the lane in the last frame, and FV1 drives on
# straight into the curve and out of its lane.
name: camera-freeze-fv1-unmitigated
description: FV1's camera freezes before a curve at 0.8 m/s, 0.8 m gap; no camera health check
seed: 1
duration_s: 45
track: ../tracks/k_track_oval.yaml
lane: outer
start_s_m: 7.0
initial_gap_m: 0.8
trucks:
  - {name: LV, id: 0}
  - {name: FV1, id: 1}
  - {name: FV2, id: 2}
center:
  schedule:
    - {t_s: 0, speed_mps: 0.8, gap_m: 0.8}
network: {delay_ms: 5, jitter_ms: 5, loss: 0.01}
perception: {mode: sensors, roi: wedge, camera_health: false}
faults:
  - {kind: camera_freeze, truck: FV1, t_s: 32}

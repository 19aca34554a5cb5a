# The paper's camera failure (section V-B), with the mitigation: at 0.8 m/s and a 0.8 m gap,
# FV1's camera freezes (the driver keeps handing out its last frame) at the end of a straight,
# just before a curve. Camera health sees identical frames while moving, the lane detector's
# input is refused, the lane is lost and FV1 stops in its lane; FV2 stops behind it. (The
# supervisor that follows the trailer on the lidar and has the leader stop the whole platoon
# is the control issue's.)
name: camera-freeze-fv1
description: FV1's camera freezes before a curve at 0.8 m/s, 0.8 m gap; camera health catches it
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
perception: {mode: sensors, roi: wedge, camera_health: true}
faults:
  - {kind: camera_freeze, truck: FV1, t_s: 32}

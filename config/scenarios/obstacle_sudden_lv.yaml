# Beyond the paper: the same box as obstacle_lv.yaml, but it falls into the lane 1.6 m ahead
# of the leader's lidar at 1.2 m/s, inside the distance the leader needs to stop at a
# comfortable rate. Emergency braking takes over (EMERGENCY_STOP: neutral, the ESCs cannot
# brake, the truck coasts), the leader stops short of the box and the followers stop too.
name: obstacle-sudden-lv
description: an obstacle appears 1.6 m ahead of the leader at 1.2 m/s; emergency braking stops it short
seed: 1
duration_s: 30
track: ../tracks/k_track_oval.yaml
lane: outer
start_s_m: 7.0
initial_gap_m: 1.0
trucks:
  - {name: LV, id: 0}
  - {name: FV1, id: 1}
  - {name: FV2, id: 2}
center:
  schedule:
    - {t_s: 0, speed_mps: 1.2, gap_m: 1.0}
network: {delay_ms: 5, jitter_ms: 5, loss: 0.01}
obstacles:
  - {s_m: 29.5, t_s: 19.5}

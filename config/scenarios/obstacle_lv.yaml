# Beyond the paper: a box (30 x 20 cm) stands in the outer lane near the end of the second
# straight. The leader, at 1.2 m/s, sees it on its lidar as it comes out of the curve; its
# emergency braking limits its speed to what it can stop in from there at a comfortable
# deceleration, and it stops short of the box; the followers stop behind it on their gaps, and
# the platoon waits.
name: obstacle-lv
description: an obstacle appears in the leader's lane at 1.2 m/s, 1.0 m gap; the LV brakes and stops short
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
  - {s_m: 29.5}

# Beyond the paper: FV2's lidar stops delivering scans at 0.8 m/s and a 0.8 m gap. Moving
# without a gap measurement, FV2 stops at once (EMERGENCY_STOP: the firmware holds neutral)
# and asks the platoon to stop; the leader brings LV and FV1 to a controlled stop ahead of it.
name: lidar-dropout-fv2
description: FV2's lidar drops out at 0.8 m/s, 0.8 m gap; FV2 emergency stop, the platoon stops
seed: 1
duration_s: 35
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
faults:
  - {kind: lidar_dropout, truck: FV2, t_s: 20}

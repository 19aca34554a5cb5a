# Beyond the paper: the cable between FV1's Jetson and its OpenCR is cut at 0.8 m/s and a
# 0.8 m gap. The firmware's command watchdog ramps FV1 to neutral on its own; the Jetson sees
# the link go and asks the platoon to stop, and the leader stops every truck.
name: link-loss-fv1
description: FV1's firmware link is cut at 0.8 m/s, 0.8 m gap; the firmware stops it, the platoon stops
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
  - {kind: link_loss, truck: FV1, t_s: 20}

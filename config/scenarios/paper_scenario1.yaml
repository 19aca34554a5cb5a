# Paper Scenario 1 (section V-A): the leader speeds up from 0.6 to 1.2 m/s while the platoon
# keeps a constant 1.2 m gap, on the K-Track's outer lane.
name: paper-scenario-1
description: LV 0.6 -> 1.2 m/s in steps, constant 1.2 m gap, three trucks on the K-Track oval
seed: 1
duration_s: 60
track: ../tracks/k_track_oval.yaml
lane: outer
start_s_m: 7.0
initial_gap_m: 1.2
trucks:
  - {name: LV, id: 0}
  - {name: FV1, id: 1}
  - {name: FV2, id: 2}
center:
  period_s: 0.1
  schedule:
    - {t_s: 0, speed_mps: 0.6, gap_m: 1.2}
    - {t_s: 15, speed_mps: 0.8, ramp_s: 3}
    - {t_s: 27, speed_mps: 1.0, ramp_s: 3}
    - {t_s: 39, speed_mps: 1.2, ramp_s: 3}
network: {delay_ms: 5, jitter_ms: 5, loss: 0.01}
# The lane and the trailer come from the real perception on rendered frames and scans.
perception: {mode: sensors, roi: wedge}
outputs: {sample_rate_hz: 20, csv: true, json: true, png: true}

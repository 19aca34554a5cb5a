# Paper Scenario 2 (section V-A): at a constant 1.0 m/s the reference gap ramps down from
# 1.2 m to 0.6 m, on the K-Track's outer lane.
name: paper-scenario-2
description: constant 1.0 m/s, gap 1.2 -> 0.6 m, three trucks on the K-Track oval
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
    - {t_s: 0, speed_mps: 1.0, gap_m: 1.2}
    - {t_s: 15, gap_m: 0.6, ramp_s: 20}
network: {delay_ms: 5, jitter_ms: 5, loss: 0.01}
# The lane and the trailer come from the real perception on rendered frames and scans.
perception: {mode: sensors, roi: wedge}
outputs: {sample_rate_hz: 20, csv: true, json: true, png: true}

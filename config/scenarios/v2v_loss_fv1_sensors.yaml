# Beyond the paper: FV1 without V2V for 5 s, with every truck's perception on its sensors, as
# paper Scenario 1's platoon speeds up (1.2 m gap). FV1, and FV2 which no longer hears FV1,
# hold a gap widened to 1.8 m on their lidars alone (DEGRADED), through the K-Track's curve,
# and close it again when V2V is back: 1.8 m ahead in the curve, the trailer is 0.4 m off the
# follower's own path, its side showing, with the truck beyond it in view across the curve.
name: v2v-loss-fv1-sensors
description: FV1 without V2V for 5 s at 0.8 m/s and a 1.2 m gap, perception on the sensors
seed: 1
duration_s: 34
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
network: {delay_ms: 5, jitter_ms: 5, loss: 0.01}
perception: {mode: sensors, roi: wedge}
faults:
  - {kind: v2v_loss, truck: FV1, t_s: 20, duration_s: 5}
outputs: {sample_rate_hz: 20, csv: true, json: true, png: true}

# Beyond the paper: FV1 loses V2V for 5 s at 0.8 m/s and a 0.8 m gap. Without its
# predecessor's reference speed it drops the feed-forward, holds a wider gap on its lidar
# alone (DEGRADED), and returns to NORMAL when V2V is back.
name: v2v-loss-fv1
description: FV1 without V2V for 5 s at 0.8 m/s, 0.8 m gap; degraded, no collision, recovery
seed: 1
duration_s: 40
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
  - {kind: v2v_loss, truck: FV1, t_s: 15, duration_s: 5}

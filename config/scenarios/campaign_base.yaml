# The fault campaign's platoon (config/sweeps/fault_campaign.yaml): three trucks on the K-Track's
# outer lane, perception on the sensors, the centre's targets constant from t 0 (the sweep sets
# speed and gap). The leader starts at the first straight's beginning; the campaign's cases add
# one fault or obstacle each, placed by position (at_s_m) far enough on for the platoon to be at
# speed and gap, and the sweep moves the whole scene round the lap (shift_s_m). A run ends
# 8 s after its onset, time for any stop to settle; on its own this scenario drives 40 s.
name: campaign-base
description: three trucks at a constant speed and gap, perception on the sensors; the fault campaign's base
seed: 1
duration_s: 40
end_after_onsets_s: 8
track: ../tracks/k_track_oval.yaml
lane: outer
start_s_m: 0.0
initial_gap_m: 0.8
trucks:
  - {name: LV, id: 0}
  - {name: FV1, id: 1}
  - {name: FV2, id: 2}
center:
  schedule:
    - {t_s: 0, speed_mps: 1.2, gap_m: 0.8}
network: {delay_ms: 5, jitter_ms: 5, loss: 0.01}
# V_r^max above the campaign's fastest target, so that 1.5 m/s is driven with room to close a gap.
max_speed_mps: 1.7
perception: {mode: sensors, roi: wedge}
outputs: {sample_rate_hz: 20, csv: true, json: true, png: false}

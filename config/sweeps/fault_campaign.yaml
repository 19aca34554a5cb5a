# The fault campaign (issue 24): every fault kind the simulator has on every truck, the centre's
# e-stop, and obstacles (in the lane, off its centre, falling in suddenly, and beside the path),
# each with its onset every 2 m of arc length round the K-Track's 49.5 m outer lane (shift_s_m
# moves the whole scene), at 0.8, 1.2 and 1.5 m/s and gaps of 0.6, 0.8 and 1.2 m, perception on
# the sensors. Every run must keep every truck in its lane and clear of the others, every
# follower's gap at least 40% of its reference, and a stop must end with every truck standing in
# its lane. Noise and V2V loss or delay last 4 s and may end in a stop or not; an obstacle
# beside the path must not stop the platoon. A stop is checked on the faulted truck and those
# behind it (a crashed follower cannot ask the trucks ahead to stop). A standing obstacle comes
# into the scene 5 m ahead of the leader's lidar, farther than the leader's slow-down zone at
# 1.5 m/s (so it is met as if it had stood there all along), and the run ends 8 s after.
#
#   cyclops-sim sweep config/sweeps/fault_campaign.yaml --out out/campaign          # every core
#   cyclops-sim sweep config/sweeps/fault_campaign.yaml --out out/campaign --sample 70
#   cyclops-sim sweep config/sweeps/fault_campaign.yaml --out out/campaign --emit parallel
# (docs/safety-campaign.md: the figures, and GNU parallel or Slurm).
scenario: ../scenarios/campaign_base.yaml
cases:
  - {name: center_estop, faults: [{kind: center_estop, at_s_m: 10}]}
  - {name: jetson_crash/LV, faults: [{kind: jetson_crash, truck: LV, at_s_m: 10}]}
  - {name: jetson_crash/FV1, faults: [{kind: jetson_crash, truck: FV1, at_s_m: 8}]}
  - {name: jetson_crash/FV2, faults: [{kind: jetson_crash, truck: FV2, at_s_m: 6}]}
  - {name: link_loss/LV, faults: [{kind: link_loss, truck: LV, at_s_m: 10}]}
  - {name: link_loss/FV1, faults: [{kind: link_loss, truck: FV1, at_s_m: 8}]}
  - {name: link_loss/FV2, faults: [{kind: link_loss, truck: FV2, at_s_m: 6}]}
  - {name: lidar_dropout/LV, faults: [{kind: lidar_dropout, truck: LV, at_s_m: 10}]}
  - {name: lidar_dropout/FV1, faults: [{kind: lidar_dropout, truck: FV1, at_s_m: 8}]}
  - {name: lidar_dropout/FV2, faults: [{kind: lidar_dropout, truck: FV2, at_s_m: 6}]}
  - {name: lane_loss/LV, faults: [{kind: lane_loss, truck: LV, at_s_m: 10}]}
  - {name: lane_loss/FV1, faults: [{kind: lane_loss, truck: FV1, at_s_m: 8}]}
  - {name: lane_loss/FV2, faults: [{kind: lane_loss, truck: FV2, at_s_m: 6}]}
  - {name: camera_freeze/LV, faults: [{kind: camera_freeze, truck: LV, at_s_m: 10}]}
  - {name: camera_freeze/FV1, faults: [{kind: camera_freeze, truck: FV1, at_s_m: 8}]}
  - {name: camera_freeze/FV2, faults: [{kind: camera_freeze, truck: FV2, at_s_m: 6}]}
  - {name: camera_black/LV, faults: [{kind: camera_black, truck: LV, at_s_m: 10}]}
  - {name: camera_black/FV1, faults: [{kind: camera_black, truck: FV1, at_s_m: 8}]}
  - {name: camera_black/FV2, faults: [{kind: camera_black, truck: FV2, at_s_m: 6}]}
  - {name: camera_noise/LV, expect: either, faults: [{kind: camera_noise, truck: LV, at_s_m: 10, noise_dn: 40, duration_s: 4}]}
  - {name: camera_noise/FV1, expect: either, faults: [{kind: camera_noise, truck: FV1, at_s_m: 8, noise_dn: 40, duration_s: 4}]}
  - {name: camera_noise/FV2, expect: either, faults: [{kind: camera_noise, truck: FV2, at_s_m: 6, noise_dn: 40, duration_s: 4}]}
  - {name: lidar_noise/LV, expect: either, faults: [{kind: lidar_noise, truck: LV, at_s_m: 10, noise_m: 0.03, duration_s: 4}]}
  - {name: lidar_noise/FV1, expect: either, faults: [{kind: lidar_noise, truck: FV1, at_s_m: 8, noise_m: 0.03, duration_s: 4}]}
  - {name: lidar_noise/FV2, expect: either, faults: [{kind: lidar_noise, truck: FV2, at_s_m: 6, noise_m: 0.03, duration_s: 4}]}
  - {name: v2v_loss/LV, expect: either, faults: [{kind: v2v_loss, truck: LV, at_s_m: 10, duration_s: 4}]}
  - {name: v2v_loss/FV1, expect: either, faults: [{kind: v2v_loss, truck: FV1, at_s_m: 8, duration_s: 4}]}
  - {name: v2v_loss/FV2, expect: either, faults: [{kind: v2v_loss, truck: FV2, at_s_m: 6, duration_s: 4}]}
  - {name: v2v_delay/LV, expect: either, faults: [{kind: v2v_delay, truck: LV, at_s_m: 10, delay_s: 0.3, duration_s: 4}]}
  - {name: v2v_delay/FV1, expect: either, faults: [{kind: v2v_delay, truck: FV1, at_s_m: 8, delay_s: 0.3, duration_s: 4}]}
  - {name: v2v_delay/FV2, expect: either, faults: [{kind: v2v_delay, truck: FV2, at_s_m: 6, delay_s: 0.3, duration_s: 4}]}
  - {name: obstacle/in_lane, obstacles: [{s_m: 16, appear_at_m: 5.0}]}
  - {name: obstacle/left, obstacles: [{s_m: 16, lateral_m: 0.12, appear_at_m: 5.0}]}
  - {name: obstacle/right, obstacles: [{s_m: 16, lateral_m: -0.12, appear_at_m: 5.0}]}
  - {name: obstacle/sudden, obstacles: [{s_m: 16, appear_at_m: 2.0}]}
  - {name: obstacle/beside, expect: drive_on, obstacles: [{s_m: 16, lateral_m: 0.35, appear_at_m: 5.0}]}
grid:
  shift_s_m: [0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30, 32, 34, 36, 38, 40, 42, 44, 46, 48]
  target_speed_mps: [0.8, 1.2, 1.5]
  target_gap_m: [0.6, 0.8, 1.2]
checks: {lane_departures: 0, collisions: 0, min_gap_fraction: 0.4, outcome: true}

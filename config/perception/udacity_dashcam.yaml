# The dash camera of shared/data/udacity (a 1280x720 highway camera, not a Cyclops camera), its
# frames resized to 640x480 before detection. Intrinsics: `cyclops-calibrate camera --images
# shared/data/udacity/camera_cal` (17 of 20 boards, RMS 0.89 px: fx 1157.39, fy 1152.04,
# cx 662.83, cy 387.87 at 1280x720), scaled to 640x480.
# The warp: the trapezoid of the Udacity write-up, (585,460) (203,720) (1127,720) (695,460) at
# 1280x720, on the two lines of a 3.7 m lane from 5 m to 35 m ahead (the origin is arbitrary: the
# camera's pose is not known, so the view's x only orders the rows).
camera:
  width_px: 640
  height_px: 480
  fx_px: 578.697
  fy_px: 768.030
  cx_px: 331.416
  cy_px: 258.577
  model: brown
  k: [-0.245376, -0.044762, 0.045769]
  p1: -0.000513
  p2: 0.000053
homography:
  image_px: [[292.5, 306.67], [101.5, 480.0], [563.5, 480.0], [347.5, 306.67]]
  floor_m: [[35.0, 1.85], [5.0, 1.85], [5.0, -1.85], [35.0, -1.85]]
view:
  near_m: 5.0
  far_m: 35.0
  half_width_m: 4.0
  px_per_m_forward: 10
  px_per_m_lateral: 40
lane:
  lane_width_m: 3.6
  line_width_m: 0.15
  # Yellow paint on light concrete is barely brighter in luma; subtracting blue separates it.
  colour_weights_bgr: [-0.5, 0.75, 0.75]
  adaptive_box_m: 1.0
  adaptive_offset_dn: 35
  base_inner: 0.2
  base_outer: 0.8
  base_min_fill: 0.1
  window_margin_m: 0.5
  window_min_px: 20
  prior_margin_m: 0.5
  min_samples: 20
  min_span_m: 4.0
  curve_span_m: 10.0
  outlier_m: 0.2
  max_residual_m: 0.15
  max_curvature_per_m: 0.02
  # The trapezoid is picked by eye: the view's lines are parallel only to a few decimetres.
  parallel_tolerance: 0.3
  preview_m: 15.0
  roi_mode: static
